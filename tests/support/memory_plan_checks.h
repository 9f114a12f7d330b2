// The planners' randomized tests: random requests, and what every memory plan must hold (aligned
// offsets, buffers inside the arena, and no shared bytes between buffers that live at the same
// time, written out again here rather than taken from live_together, so the planners are checked
// against it).
#pragma once

#include <doctest/doctest.h>

#include <vector>

#include "runtime/memory_planner.h"
#include "tests/support/test_random.h"

namespace egp::test {

// 1..60 buffers of 0..5000 bytes living over steps -1..50, a quarter of them private to one of
// three chains of step 20; `total` gets their sizes rounded up to 64 bytes, summed.
inline std::vector<BufferRequest> random_requests(std::mt19937_64& rng, size_t* total) {
  std::vector<BufferRequest> r(static_cast<size_t>(random_int(rng, 1, 60)));
  *total = 0;
  for (BufferRequest& b : r) {
    b.bytes = static_cast<size_t>(random_int(rng, 0, 5000));
    b.first_use = random_int(rng, -1, 40);
    b.last_use = b.first_use + random_int(rng, 0, 10);
    if (random_int(rng, 0, 3) == 0) {
      b.first_use = b.last_use = 20;
      b.chain = random_int(rng, 0, 2);
      b.chain_first = random_int(rng, 0, 8);
      b.chain_last = b.chain_first + random_int(rng, 0, 4);
    }
    *total += (b.bytes + 63) / 64 * 64;
  }
  return r;
}

inline void check_plan_is_sound(const std::vector<BufferRequest>& r, const MemoryPlan& p, size_t alignment) {
  auto overlap = [](size_t a, size_t an, size_t b, size_t bn) { return a < b + bn && b < a + an; };
  for (size_t i = 0; i < r.size(); ++i) {
    CHECK(p.offsets[i] % alignment == 0);
    CHECK(p.offsets[i] + r[i].bytes <= p.arena_bytes);
    for (size_t j = i + 1; j < r.size(); ++j) {
      bool together = r[i].first_use <= r[j].last_use && r[j].first_use <= r[i].last_use;
      if (together && r[i].chain >= 0 && r[i].chain == r[j].chain)  // one thread runs a chain in turn
        together = r[i].chain_first <= r[j].chain_last && r[j].chain_first <= r[i].chain_last;
      if (!together || !r[i].bytes || !r[j].bytes) continue;
      INFO("buffers " << i << " and " << j);
      CHECK_FALSE(overlap(p.offsets[i], r[i].bytes, p.offsets[j], r[j].bytes));
    }
  }
}

}  // namespace egp::test

// What every memory plan must hold, for the planners' randomized tests: aligned offsets, buffers
// inside the arena, and no shared bytes between buffers that live at the same time (written out
// again here rather than taken from live_together, so the planners are checked against it).
#pragma once

#include <doctest/doctest.h>

#include <vector>

#include "runtime/memory_planner.h"

namespace egp::test {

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

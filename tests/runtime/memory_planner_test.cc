// The static memory planner: overlapping lifetimes never share bytes, disjoint ones do, and the
// arena is no larger than the sum of the buffers.
#include <doctest/doctest.h>

#include <algorithm>

#include "runtime/memory_planner.h"
#include "tests/support/memory_plan_checks.h"
#include "tests/support/test_random.h"

namespace egp {
namespace {

TEST_CASE("plan_memory reuses bytes of buffers whose lifetimes do not overlap") {
  // a chain: 0 -> 1 -> 2; buffer 0 dies before buffer 2 is born.
  std::vector<BufferRequest> r = {{1000, 0, 1}, {1000, 1, 2}, {1000, 2, 3}};
  MemoryPlan p = plan_memory(r, 64);
  CHECK(p.offsets[0] == p.offsets[2]);
  CHECK(p.offsets[0] != p.offsets[1]);
  CHECK(p.arena_bytes == 2 * 1024);
}

TEST_CASE("plan_memory fills the smallest gap that fits") {
  // Big buffers pinned at both ends of time leave a gap only a small buffer fits.
  std::vector<BufferRequest> r = {{4096, 0, 10}, {1024, 0, 1}, {4096, 0, 10}, {512, 5, 6}};
  MemoryPlan p = plan_memory(r, 64);
  CHECK(p.offsets[3] == p.offsets[1]);  // reuses the dead 1024-byte slot, not fresh space
  CHECK(p.arena_bytes == 4096 * 2 + 1024);
}

TEST_CASE("buffers of one chain share bytes by their times in it, buffers of two chains never") {
  auto chained = [](int chain, int first, int last) {
    BufferRequest b{1000, 5, 5};
    b.chain = chain;
    b.chain_first = first;
    b.chain_last = last;
    return b;
  };
  const BufferRequest a = chained(0, 0, 1), b = chained(0, 2, 3), c = chained(1, 2, 3), shared{1000, 5, 5};
  CHECK_FALSE(live_together(a, b));
  CHECK(live_together(a, chained(0, 1, 2)));
  CHECK(live_together(a, c));       // another chain, run at the same time on another thread
  CHECK(live_together(a, shared));  // read by several chains
  CHECK_FALSE(live_together(a, BufferRequest{1000, 6, 7}));  // a later step
  const MemoryPlan p = plan_memory({a, b, c}, 64);
  CHECK(p.offsets[0] == p.offsets[1]);
  CHECK(p.arena_bytes == 2 * 1024);
}

TEST_CASE("plan_memory never overlaps live buffers (randomized)") {
  auto rng = test::make_rng(11);
  for (int round = 0; round < 200; ++round) {
    size_t total = 0;
    const std::vector<BufferRequest> r = test::random_requests(rng, &total);
    MemoryPlan p = plan_memory(r, 64);
    CHECK(p.arena_bytes <= total);
    INFO("round " << round);
    test::check_plan_is_sound(r, p, 64);
  }
}

}  // namespace
}  // namespace egp

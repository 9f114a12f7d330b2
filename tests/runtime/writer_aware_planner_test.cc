// The writer-aware planner: buffers live at the same time never share bytes, and where bytes
// can be reused by the thread that wrote them last, they are.
#include <doctest/doctest.h>

#include <vector>

#include "runtime/memory_planner.h"
#include "runtime/writer_aware_planner.h"
#include "tests/support/memory_plan_checks.h"
#include "tests/support/test_random.h"

namespace egp {
namespace {

BufferWrite whole(size_t request, int step, size_t bytes, bool split) {
  BufferWrite w;
  w.request = request;
  w.step = step;
  w.bytes = bytes;
  w.thread = split ? kEveryThread : 0;
  return w;
}

TEST_CASE("cross_thread_write_bytes counts the bytes a thread writes over another thread's") {
  // Two buffers in the same bytes, one after the other: A split over 2 threads, B on the caller.
  const std::vector<BufferRequest> r = {{1024, 0, 0}, {1024, 1, 1}};
  const std::vector<BufferWrite> w = {whole(0, 0, 1024, true), whole(1, 1, 1024, false)};
  MemoryPlan same;
  same.offsets = {0, 0};
  same.arena_bytes = 1024;
  // A's second half goes over B's (caller's) bytes, then B's second half over A's thread 1.
  CHECK(cross_thread_write_bytes(r, w, 2, same) == 1024);
  // In 4 parts: A's parts 1..3 over the caller's bytes, then B over them.
  CHECK(cross_thread_write_bytes(r, w, 4, same) == 2 * 768);
  MemoryPlan apart;
  apart.offsets = {0, 1024};
  apart.arena_bytes = 2048;
  CHECK(cross_thread_write_bytes(r, w, 2, apart) == 0);
}

TEST_CASE("plan_memory_by_writer keeps a caller-written buffer off another thread's bytes when that costs less") {
  // A and C (split, 4 KB) take turns with B (caller, 3.5 KB) in the same bytes under plan_memory:
  // 1.5 KB of B lands on A's thread-1 half, and C's thread 1 writes back over them. Apart, B
  // costs 3.5 KB of arena, weighed at kArenaGrowthCost each (0.25): less than the 1.5 KB.
  const size_t kb = 1024;
  REQUIRE(kArenaGrowthCost * 3.5 * kb < 1.5 * kb);
  const std::vector<BufferRequest> r = {{4 * kb, 0, 0}, {3 * kb + kb / 2, 1, 1}, {4 * kb, 2, 2}};
  const std::vector<BufferWrite> w = {whole(0, 0, 4 * kb, true), whole(1, 1, r[1].bytes, false), whole(2, 2, 4 * kb, true)};
  const MemoryPlan by_size = plan_memory(r, 64);
  CHECK(by_size.arena_bytes == 4 * kb);
  CHECK(cross_thread_write_bytes(r, w, 2, by_size) == 3 * kb);
  const MemoryPlan by_writer = plan_memory_by_writer(r, w, 2, 64);
  CHECK(by_writer.offsets == std::vector<size_t>{0, 4 * kb, 0});
  CHECK(by_writer.arena_bytes == 7 * kb + kb / 2);
  CHECK(cross_thread_write_bytes(r, w, 2, by_writer) == 0);
}

TEST_CASE("plan_memory_by_writer places a split buffer where each thread's part was its own") {
  // B (split, 2 KB) follows A (split, 4 KB): at offset 0 thread 1 would write over A's thread 0
  // half; centred at A's middle, every byte of B goes to the thread that wrote it.
  const size_t kb = 1024;
  const std::vector<BufferRequest> r = {{4 * kb, 0, 0}, {2 * kb, 1, 1}};
  const std::vector<BufferWrite> w = {whole(0, 0, 4 * kb, true), whole(1, 1, 2 * kb, true)};
  // Both at 0: A's thread 0 writes over B's thread-1 half, and B's thread 1 over A's thread-0 one.
  CHECK(cross_thread_write_bytes(r, w, 2, plan_memory(r, 64)) == 2 * kb);
  const MemoryPlan p = plan_memory_by_writer(r, w, 2, 64);
  CHECK(p.offsets[0] == 0);
  CHECK(p.offsets[1] == kb);
  CHECK(p.arena_bytes == 4 * kb);
  CHECK(cross_thread_write_bytes(r, w, 2, p) == 0);
}

TEST_CASE("plan_memory_by_writer never overlaps live buffers (randomized)") {
  auto rng = test::make_rng(0x3A1);
  for (int round = 0; round < 200; ++round) {
    const int threads = test::random_int(rng, 2, 5);
    size_t total = 0;
    const std::vector<BufferRequest> r = test::random_requests(rng, &total);
    std::vector<BufferWrite> w;
    for (size_t i = 0; i < r.size(); ++i) {
      const BufferRequest& b = r[i];
      // One to four writes into it while it lives, some of them into a part (a view).
      for (int k = test::random_int(rng, 1, 4); k > 0; --k) {
        BufferWrite x = whole(i, test::random_int(rng, b.first_use, b.last_use), 0, test::random_int(rng, 0, 2) == 1);
        if (b.chain >= 0) x.thread = b.chain % threads;  // a chain's ops write on its thread
        x.offset = static_cast<size_t>(test::random_int(rng, 0, static_cast<int>(b.bytes / 2)));
        x.bytes = static_cast<size_t>(test::random_int(rng, 0, static_cast<int>(b.bytes - x.offset)));
        w.push_back(x);
      }
    }
    const MemoryPlan p = plan_memory_by_writer(r, w, threads, 64);
    INFO("round " << round << ", " << threads << " threads");
    // The first pass never grows past the live buffers' end (at most `total`); the second places
    // nothing past the first pass's arena plus the buffer.
    CHECK(p.arena_bytes <= 2 * total);
    test::check_plan_is_sound(r, p, 64);
  }
}

}  // namespace
}  // namespace egp

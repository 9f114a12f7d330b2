// Memory planning for a multi-threaded session: buffers go where the thread that will write each
// part of them wrote last.
//
// A split op's threads write consecutive parts of its output (pthreadpool hands thread k the
// k-th share of the tiles, and every op tiles by pixels). A core that writes a cache line another
// core holds dirty must first fetch it from there: on this project's 2-vCPU x86 VM (432 ns round
// trip between the two) an XNNPACK 1x1 conv writing 6.3 MB took 1.7x as long when each thread's
// part was last written by the other thread; reading such data cost next to nothing (prefetch
// hides it). The size-ordered planner (memory_planner.h) reuses bytes without regard to who wrote
// them, so at 2 threads about half of every output lands on the other core's lines. This planner
// places buffers in time order and picks, among the free places, the one where the fewest bytes
// change writer, weighing each byte the arena grows by as kArenaGrowthCost such bytes.
#pragma once

#include <cstddef>
#include <vector>

#include "runtime/memory_planner.h"

namespace egp {

// The price of a byte of arena growth in bytes written over another thread's. Measured on the
// network at 2 threads (bench --alternate): at 1 the arena grew 8.7 -> 12.0 MB and the bytes
// written over another thread's fell 15.6 -> 9.8 MB per frame; at 0.25, 16.9 MB and 4.1 MB.
inline constexpr double kArenaGrowthCost = 0.25;

// One op's write into a buffer: `bytes` at `offset` into request `request`, at step `step` (the
// requests' first_use/last_use scale), by thread `thread` alone or, with kEveryThread, by every
// thread in equal consecutive parts (thread k the k-th). The caller's thread is thread 0.
inline constexpr int kEveryThread = -1;

struct BufferWrite {
  size_t request = 0;
  int step = 0;
  size_t offset = 0;
  size_t bytes = 0;
  int thread = kEveryThread;
};

// `threads` >= 2. Lifetimes as in plan_memory: overlapping ones never share bytes.
MemoryPlan plan_memory_by_writer(const std::vector<BufferRequest>& requests, const std::vector<BufferWrite>& writes,
                                 int threads, size_t alignment);

// Bytes per frame, once frames follow each other, that a thread writes over bytes another thread
// wrote last, under a plan's offsets: what plan_memory_by_writer minimises.
size_t cross_thread_write_bytes(const std::vector<BufferRequest>& requests, const std::vector<BufferWrite>& writes,
                                int threads, const MemoryPlan& plan);

}  // namespace egp

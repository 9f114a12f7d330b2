// Static memory planning: greedy by size over buffer lifetimes (as in TFLite's arena planner and
// XNNPACK's memory planner). Buffers whose lifetimes overlap never share bytes; the others may.
#pragma once

#include <cstddef>
#include <vector>

namespace egp {

struct BufferRequest {
  size_t bytes = 0;
  int first_use = 0;  // op index that writes it first (or -1 for "before the first op")
  int last_use = 0;   // op index that reads it last (inclusive)
};

struct MemoryPlan {
  std::vector<size_t> offsets;  // one per request, multiples of `alignment`
  size_t arena_bytes = 0;
};

// Largest buffers are placed first, each into the lowest-addressed gap that fits among the
// already-placed buffers it overlaps in time. `alignment` must be a power of two.
MemoryPlan plan_memory(const std::vector<BufferRequest>& requests, size_t alignment);

}  // namespace egp

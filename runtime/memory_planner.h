// Static memory planning: greedy by size over buffer lifetimes (as in TFLite's arena planner and
// XNNPACK's memory planner). Buffers whose lifetimes overlap never share bytes; the others may.
// Within a step of chains (op_schedule.h) every buffer lives through the whole step, except that
// the buffers of one chain alone may share bytes among themselves by their times in the chain.
#pragma once

#include <cstddef>
#include <vector>

namespace egp {

struct BufferRequest {
  size_t bytes = 0;
  int first_use = 0;  // step that writes it first (or -1 for "before the first step")
  int last_use = 0;   // step that reads it last (inclusive)
  // Touched by the ops of one chain only (-1 otherwise): that chain's id, and the positions in
  // it of the first writer and the last reader (inclusive).
  int chain = -1;
  int chain_first = 0;
  int chain_last = 0;
};

// Whether two buffers may be in use at the same time, so must not share bytes.
bool live_together(const BufferRequest& a, const BufferRequest& b);

struct MemoryPlan {
  std::vector<size_t> offsets;  // one per request, multiples of `alignment`
  size_t arena_bytes = 0;
};

// Largest buffers are placed first, each into the lowest-addressed gap that fits among the
// already-placed buffers live together with it. `alignment` must be a power of two.
MemoryPlan plan_memory(const std::vector<BufferRequest>& requests, size_t alignment);

}  // namespace egp

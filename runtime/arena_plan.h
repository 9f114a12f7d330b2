// Where every tensor of a graph lives in the one arena, and which ops need to run at all.
// Used by Session::create and by `egopose convert` (so the arena figure it prints is this one).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/format/egp_generated.h"
#include "runtime/op_schedule.h"

namespace egp {

// XNNPACK may read (never write) XNN_EXTRA_BYTES = 16 past a tensor; 64 keeps SIMD tails of our
// own kernels safe too.
inline constexpr size_t kTensorSlackBytes = 64;
inline constexpr size_t kArenaAlignment = 64;

struct ArenaPlan {
  std::vector<bool> op_enabled;        // ops that contribute to a requested output
  OpSchedule schedule;                 // the order they run in (op_schedule.h)
  std::vector<int64_t> tensor_offset;  // byte offset in the arena, -1 when the tensor is never stored
  size_t arena_bytes = 0;
  size_t in_place_ops = 0;             // ops whose output reuses their input's bytes
  // With threads >= 2: bytes a frame writes over bytes another thread wrote last
  // (writer_aware_planner.h), and what the size-ordered plan (plan_memory) would have written.
  size_t cross_thread_write_bytes = 0;
  size_t cross_thread_write_bytes_by_size = 0;
};

// Ops able to write their output over their first input (elementwise, same shape).
bool op_allows_in_place(const fb::Op& op, const fb::Model& graph);

// `wanted_outputs` holds indices into graph.outputs(); empty means every output. With `threads`
// >= 2 the ops are scheduled (op_schedule.h) and the buffers placed (writer_aware_planner.h) for
// a pool of that many; `element_bytes` is what the session stores per element (2 in an fp16
// session: the first half of each buffer).
ArenaPlan plan_arena(const fb::Model& graph, const std::vector<int>& wanted_outputs, int threads = 1,
                     size_t element_bytes = 4);

}  // namespace egp

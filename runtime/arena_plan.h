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
  // With ArenaPlanOptions::count_cross_thread_writes: bytes a frame writes over bytes another
  // thread wrote last (writer_aware_planner.h), and what the size-ordered plan (plan_memory) would
  // have written.
  size_t cross_thread_write_bytes = 0;
  size_t cross_thread_write_bytes_by_size = 0;
};

// Ops able to write their output over their first input (elementwise, same shape).
bool op_allows_in_place(const fb::Op& op, const fb::Model& graph);

// Whom the plan is for.
struct ArenaPlanOptions {
  // With 2+, the ops are scheduled (op_schedule.h) and the buffers placed (writer_aware_planner.h)
  // for a pool of that many.
  int threads = 1;
  // What the session stores per element (2 in an fp16 session: the first half of each buffer).
  size_t element_bytes = 4;
  // Fill ArenaPlan::cross_thread_write_bytes*: two replays of the frame's writes and a second plan,
  // for the profile only (2+ threads).
  bool count_cross_thread_writes = false;
};

// `wanted_outputs` holds indices into graph.outputs(); empty means every output.
ArenaPlan plan_arena(const fb::Model& graph, const std::vector<int>& wanted_outputs, const ArenaPlanOptions& options = {});

}  // namespace egp

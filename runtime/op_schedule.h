// The order a multi-threaded session runs its ops in: the network's heads as chains side by side.
//
// Splitting every op over the threads costs a parallel region per op, and the heads' convs are
// small (64 channels on 32x32 and smaller maps): at 2 threads on the project's VM they ran at
// 0.84 of their 1-thread time. But the heads on the two big maps do not depend on each other
// once the BiFPN has made its last big outputs. The schedule looks for the longest tail of the op
// list that falls into independent chains (ops linked through the tensors they write and read),
// at least kMinChainsPerThread per thread and none with more than a thread's share of the work:
// on the network at 2 threads, from the BiFPN's last 16x16 node on, the five heads on 32x32 and
// on 16x16 (10 chains) and the rest (one more). At 4 threads there is no such tail (the hand
// head's 32x32 chain alone is a third of the heads' work), and at 1 thread none is looked for.
//
// A session runs the tail in one parallel region: each chain whole on one thread, the thread the
// schedule deals it to unless another runs out of work first and takes it (pthreadpool hands
// thread k the k-th share of the chains, and lets an idle thread steal from the end of another's
// share). The ops and kernels are the same at every thread count, so the outputs keep their bits.
#pragma once

#include <cstdint>
#include <vector>

#include "runtime/format/egp_generated.h"

namespace egp {

struct OpStep {
  // Graph op indices in run order.
  std::vector<uint32_t> ops;
  // A single op worth a parallel region of its own (worth_parallel).
  bool split = false;
  // Chains side by side (empty for a single op): chain k is ops[chain_begin[k], chain_begin[k + 1]),
  // meant for thread chain_thread[k].
  std::vector<uint32_t> chain_begin;
  std::vector<int> chain_thread;

  size_t chain_count() const { return chain_begin.empty() ? 0 : chain_begin.size() - 1; }
};

struct OpSchedule {
  std::vector<OpStep> steps;
  std::vector<int> step_of_op;  // per graph op: its step, -1 when disabled
};

// `enabled` holds, per graph op, whether it runs (ArenaPlan::op_enabled). With threads < 2, or
// no tail of independent chains, every op is a step of its own, in graph order.
OpSchedule schedule_ops(const fb::Model& graph, const std::vector<bool>& enabled, int threads);

}  // namespace egp

// A rough cost of one op in multiply-adds (or element touches for memory-bound ops). Session uses
// it to run small ops on the caller's thread: waking the pool costs microseconds, which is more
// than a 2x2x64 head conv takes, and the network has 401 ops, many of them tiny.
#pragma once

#include <cstdint>

#include "runtime/format/egp_generated.h"

namespace egp {

uint64_t op_cost(const fb::Op& op, const fb::Model& graph);

// Ops cheaper than this run single-threaded even in a multi-threaded session (2^17..2^20 were
// measured on the opset-13 export at 2 threads; 2^18-2^19 were best, ~10.4 ms vs ~11.8 ms).
inline constexpr uint64_t kParallelCostThreshold = 1u << 18;

}  // namespace egp

// A rough cost of one op in multiply-adds (or element touches for memory-bound ops). Session uses
// it to run small ops on the caller's thread: waking the pool costs microseconds, which is more
// than a 2x2x64 head conv takes, and the network has 401 ops, many of them tiny.
#pragma once

#include <cstdint>

#include "runtime/format/egp_generated.h"

namespace egp {

uint64_t op_cost(const fb::Op& op, const fb::Model& graph);

// Ops cheaper than this run single-threaded even in a multi-threaded session.
inline constexpr uint64_t kParallelCostThreshold = 1u << 17;

}  // namespace egp

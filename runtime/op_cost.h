// A rough cost of one op in multiply-adds (or element touches for memory-bound ops). Session uses
// it to run small ops on the caller's thread: waking the pool costs microseconds, which is more
// than a 2x2x64 head conv takes, and the network has 401 ops, many of them tiny.
#pragma once

#include <cstdint>

#include "runtime/format/egp_generated.h"

namespace egp {

uint64_t op_cost(const fb::Op& op, const fb::Model& graph);

// Whether an op is worth a parallel region in a multi-threaded session: its op_cost against a
// threshold per type, measured op by op at 2 threads on the opset-13 export (bench --profile, the
// same ops run serial and parallel): our row-tiled weighted sums pay from 2^12 element touches
// (the 32x32 BiFPN nodes went 34 -> 20 us), XNNPACK's depthwise convolutions from 2^16 taps, the
// pixel-chunked SE squeeze from 2^14 values, and dense convolutions and the rest only from 2^18
// (below it the 2x2..4x4 head convs and the SE channel-scale Mul got slower).
bool worth_parallel(const fb::Op& op, const fb::Model& graph);

}  // namespace egp

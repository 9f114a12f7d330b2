// The convolutions that write the network's outputs, in an fp16 session, accumulate in fp32.
// XNNPACK's f16 GEMMs accumulate in half, so every output of a K-term dot product carries ~sqrt(K)
// half-ulps of error; in the last convolution (the heads' 64-channel pointwise convs, nothing
// after them to average it out) that alone was 3-6e-3 of max|fp32| on the 3056-step model, where
// fp16 storage costs 0.5-1.7e-3 on the heads (tools/fp16_rounding_floor.py). Those widen their input,
// run XNNPACK's f32 operator and narrow the result; the tensors between ops stay halves.
#pragma once

#include "runtime/ops/xnn_convolution.h"

namespace egp {

// True when the op's output is a graph output or a view of one.
bool writes_graph_output(const OpContext& ctx);
// A dense (or grouped) convolution; not depthwise.
Status create_output_convolution_f32(const OpContext& ctx, const ConvolutionSpec& spec, std::unique_ptr<PreparedOp>* out);

}  // namespace egp

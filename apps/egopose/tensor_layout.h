// Layout conversions at the boundary: ONNX tensors are NCHW, the runtime is NHWC.
#pragma once

#include <cstddef>

namespace egp {

void nchw_to_nhwc(const float* in, size_t channels, size_t height, size_t width, float* out);
void nhwc_to_nchw(const float* in, size_t height, size_t width, size_t channels, float* out);

}  // namespace egp

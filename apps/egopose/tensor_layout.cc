#include "apps/egopose/tensor_layout.h"

namespace egp {

void nchw_to_nhwc(const float* in, size_t channels, size_t height, size_t width, float* out) {
  for (size_t c = 0; c < channels; ++c)
    for (size_t p = 0; p < height * width; ++p) out[p * channels + c] = in[c * height * width + p];
}

void nhwc_to_nchw(const float* in, size_t height, size_t width, size_t channels, float* out) {
  for (size_t p = 0; p < height * width; ++p)
    for (size_t c = 0; c < channels; ++c) out[c * height * width + p] = in[p * channels + c];
}

}  // namespace egp

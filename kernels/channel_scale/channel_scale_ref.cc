// Reference twin: the spec.
#include "kernels/channel_scale/channel_scale.h"

namespace egp::kernels {

void channel_scale_ref(const float* x, const float* scale, float* y, int channels, size_t pixel_begin,
                       size_t pixel_end) {
  const size_t c_count = static_cast<size_t>(channels);
  for (size_t p = pixel_begin; p < pixel_end; ++p) {
    for (size_t c = 0; c < c_count; ++c) y[p * c_count + c] = x[p * c_count + c] * scale[c];
  }
}

}  // namespace egp::kernels

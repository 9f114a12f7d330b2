#include "kernels/channel_scale/channel_scale.h"

namespace egp::kernels {

void channel_scale_scalar(const float* x, const float* scale, float* y, int channels, size_t pixel_begin,
                          size_t pixel_end) {
  const size_t c_count = static_cast<size_t>(channels);
  const float* xp = x + pixel_begin * c_count;
  float* yp = y + pixel_begin * c_count;
  for (size_t p = pixel_begin; p < pixel_end; ++p, xp += c_count, yp += c_count) {
    for (size_t c = 0; c < c_count; ++c) yp[c] = xp[c] * scale[c];
  }
}

}  // namespace egp::kernels

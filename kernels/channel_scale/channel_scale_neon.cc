#include "kernels/channel_scale/channel_scale.h"
#include "kernels/internal/math_neon.h"

namespace egp::kernels {

void channel_scale_neon(const float* x, const float* scale, float* y, int channels, size_t pixel_begin,
                        size_t pixel_end) {
  const size_t c_count = static_cast<size_t>(channels);
  const size_t c_main = c_count & ~static_cast<size_t>(3);
  const float* xp = x + pixel_begin * c_count;
  float* yp = y + pixel_begin * c_count;
  for (size_t p = pixel_begin; p < pixel_end; ++p, xp += c_count, yp += c_count) {
    size_t c = 0;
    for (; c < c_main; c += 4) vst1q_f32(yp + c, vmulq_f32(vld1q_f32(xp + c), vld1q_f32(scale + c)));
    for (; c < c_count; ++c) yp[c] = xp[c] * scale[c];
  }
}

}  // namespace egp::kernels

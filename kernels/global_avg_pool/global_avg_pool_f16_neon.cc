// FP16 twin: halves widened and summed in fp32 (a half accumulator would lose the small terms of
// a 64x64 map), 8 channels at a time, the mean narrowed once.
#include "kernels/global_avg_pool/global_avg_pool.h"
#include "kernels/internal/math_neon_f16.h"

namespace egp::kernels {

void global_avg_pool_f16_neon(const uint16_t* x, size_t pixels, int channels, uint16_t* out, int channel_begin,
                              int channel_end) {
  using namespace internal;
  const size_t c_count = static_cast<size_t>(channels);
  const float32x4_t inv = vdupq_n_f32(1.0f / static_cast<float>(pixels));
  size_t c = static_cast<size_t>(channel_begin);
  const size_t c_end = static_cast<size_t>(channel_end);
  for (; c < c_end; c += 8) {
    const size_t n = c_end - c < 8 ? c_end - c : 8;
    float32x4_t lo = vdupq_n_f32(0.0f), hi = vdupq_n_f32(0.0f);
    for (size_t p = 0; p < pixels; ++p) {
      const uint16_t* cell = x + p * c_count + c;
      const float16x8_t v = n == 8 ? load_f16x8(cell) : load_partial_f16x8(cell, n);
      lo = vaddq_f32(lo, vcvt_f32_f16(vget_low_f16(v)));
      hi = vaddq_f32(hi, vcvt_high_f32_f16(v));
    }
    const float16x8_t mean = vcvt_high_f16_f32(vcvt_f16_f32(vmulq_f32(lo, inv)), vmulq_f32(hi, inv));
    if (n == 8) {
      store_f16x8(out + c, mean);
    } else {
      store_partial_f16x8(out + c, mean, n);
    }
  }
}

}  // namespace egp::kernels

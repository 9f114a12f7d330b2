// FP16 twin: halves widened and summed in fp32 (a half accumulator would lose the small terms of
// a 64x64 map), 32 channels at a time (four vectors: one pass over the pixels loads and converts
// 32 halves per loop step), then 8, then the last 1-7; the mean narrowed once. The widening is
// the cost fp32 does not have: two conversions per 8 halves on top of the two adds.
#include "kernels/global_avg_pool/global_avg_pool.h"
#include "kernels/internal/math_neon_f16.h"

namespace egp::kernels {
namespace {

// Means of kVecs vectors of channels at x (`lanes` < 8 valid only when kVecs == 1).
template <int kVecs>
void pool_slice(const uint16_t* x, size_t pixels, size_t c_count, float32x4_t inv, uint16_t* out, size_t lanes) {
  using namespace internal;
  float32x4_t lo[kVecs], hi[kVecs];
  for (int k = 0; k < kVecs; ++k) lo[k] = hi[k] = vdupq_n_f32(0.0f);
  for (size_t p = 0; p < pixels; ++p, x += c_count) {
    for (int k = 0; k < kVecs; ++k) {
      const float16x8_t v = kVecs == 1 && lanes < 8 ? load_partial_f16x8(x, lanes) : load_f16x8(x + 8 * k);
      lo[k] = vaddq_f32(lo[k], vcvt_f32_f16(vget_low_f16(v)));
      hi[k] = vaddq_f32(hi[k], vcvt_high_f32_f16(v));
    }
  }
  for (int k = 0; k < kVecs; ++k) {
    const float16x8_t mean = vcvt_high_f16_f32(vcvt_f16_f32(vmulq_f32(lo[k], inv)), vmulq_f32(hi[k], inv));
    if (kVecs == 1 && lanes < 8) {
      store_partial_f16x8(out, mean, lanes);
    } else {
      store_f16x8(out + 8 * k, mean);
    }
  }
}

}  // namespace

void global_avg_pool_f16_neon(const uint16_t* x, size_t pixels, int channels, uint16_t* out, int channel_begin,
                              int channel_end) {
  const size_t c_count = static_cast<size_t>(channels);
  const float32x4_t inv = vdupq_n_f32(1.0f / static_cast<float>(pixels));
  size_t c = static_cast<size_t>(channel_begin);
  const size_t c_end = static_cast<size_t>(channel_end);
  for (; c + 32 <= c_end; c += 32) pool_slice<4>(x + c, pixels, c_count, inv, out + c, 8);
  for (; c + 8 <= c_end; c += 8) pool_slice<1>(x + c, pixels, c_count, inv, out + c, 8);
  if (c < c_end) pool_slice<1>(x + c, pixels, c_count, inv, out + c, c_end - c);
}

}  // namespace egp::kernels

#include "kernels/global_avg_pool/global_avg_pool.h"
#include "kernels/internal/math_neon.h"

namespace egp::kernels {
namespace {

constexpr size_t kPixelBlock = 64;  // pixels summed in plain float before the compensated add

// Means of kVecs full vectors of channels starting at x: block sums of kPixelBlock pixels (two
// partial sums each) added to the total with Kahan compensation.
template <int kVecs>
void pool_block(const float* x, size_t pixels, size_t c_count, float* out) {
  float32x4_t total[kVecs];
  float32x4_t comp[kVecs];
  for (int v = 0; v < kVecs; ++v) {
    total[v] = vdupq_n_f32(0.0f);
    comp[v] = vdupq_n_f32(0.0f);
  }
  const float* xp = x;
  for (size_t p0 = 0; p0 < pixels; p0 += kPixelBlock) {
    const size_t p_end = p0 + kPixelBlock < pixels ? p0 + kPixelBlock : pixels;
    float32x4_t even[kVecs];
    float32x4_t odd[kVecs];
    for (int v = 0; v < kVecs; ++v) {
      even[v] = vdupq_n_f32(0.0f);
      odd[v] = vdupq_n_f32(0.0f);
    }
    size_t p = p0;
    for (; p + 2 <= p_end; p += 2, xp += 2 * c_count) {
      for (int v = 0; v < kVecs; ++v) {
        even[v] = vaddq_f32(even[v], vld1q_f32(xp + 4 * v));
        odd[v] = vaddq_f32(odd[v], vld1q_f32(xp + c_count + 4 * v));
      }
    }
    if (p < p_end) {
      for (int v = 0; v < kVecs; ++v) even[v] = vaddq_f32(even[v], vld1q_f32(xp + 4 * v));
      xp += c_count;
    }
    for (int v = 0; v < kVecs; ++v) {
      const float32x4_t y = vsubq_f32(vaddq_f32(even[v], odd[v]), comp[v]);
      const float32x4_t t = vaddq_f32(total[v], y);
      comp[v] = vsubq_f32(vsubq_f32(t, total[v]), y);
      total[v] = t;
    }
  }
  const float32x4_t n = vdupq_n_f32(static_cast<float>(pixels));
  for (int v = 0; v < kVecs; ++v) vst1q_f32(out + 4 * v, vdivq_f32(total[v], n));
}

}  // namespace

void global_avg_pool_neon(const float* x, size_t pixels, int channels, float* out, int channel_begin,
                          int channel_end) {
  const size_t c_count = static_cast<size_t>(channels);
  int c = channel_begin;
  for (; c + 16 <= channel_end; c += 16) pool_block<4>(x + c, pixels, c_count, out + c);
  for (; c + 4 <= channel_end; c += 4) pool_block<1>(x + c, pixels, c_count, out + c);
  if (c < channel_end) {
    // Fewer than 4 channels left: gather them into a vector per pixel (same arithmetic).
    const size_t rest = static_cast<size_t>(channel_end - c);
    float32x4_t total = vdupq_n_f32(0.0f);
    float32x4_t comp = vdupq_n_f32(0.0f);
    const float* xp = x + c;
    for (size_t p0 = 0; p0 < pixels; p0 += kPixelBlock) {
      const size_t p_end = p0 + kPixelBlock < pixels ? p0 + kPixelBlock : pixels;
      float32x4_t even = vdupq_n_f32(0.0f);
      float32x4_t odd = vdupq_n_f32(0.0f);
      size_t p = p0;
      for (; p + 2 <= p_end; p += 2, xp += 2 * c_count) {
        even = vaddq_f32(even, internal::load_partial_neon(xp, rest));
        odd = vaddq_f32(odd, internal::load_partial_neon(xp + c_count, rest));
      }
      if (p < p_end) {
        even = vaddq_f32(even, internal::load_partial_neon(xp, rest));
        xp += c_count;
      }
      const float32x4_t y = vsubq_f32(vaddq_f32(even, odd), comp);
      const float32x4_t t = vaddq_f32(total, y);
      comp = vsubq_f32(vsubq_f32(t, total), y);
      total = t;
    }
    internal::store_partial_neon(out + c, vdivq_f32(total, vdupq_n_f32(static_cast<float>(pixels))), rest);
  }
}

}  // namespace egp::kernels

// Portable twin: the same blocked, compensated summation as the SIMD twins, 16 channels at a time.
#include "kernels/global_avg_pool/global_avg_pool.h"

namespace egp::kernels {
namespace {

constexpr int kChannelBlock = 16;   // channels summed together: one pass over the pixels per block
constexpr size_t kPixelBlock = 64;  // pixels summed in plain float before the compensated add

}  // namespace

void global_avg_pool_scalar(const float* x, size_t pixels, int channels, float* out, int channel_begin,
                            int channel_end) {
  const size_t c_count = static_cast<size_t>(channels);
  for (int c0 = channel_begin; c0 < channel_end; c0 += kChannelBlock) {
    const int width = channel_end - c0 < kChannelBlock ? channel_end - c0 : kChannelBlock;
    float total[kChannelBlock] = {};
    float comp[kChannelBlock] = {};
    const float* xp = x + c0;
    for (size_t p0 = 0; p0 < pixels; p0 += kPixelBlock) {
      const size_t p_end = p0 + kPixelBlock < pixels ? p0 + kPixelBlock : pixels;
      float even[kChannelBlock] = {};
      float odd[kChannelBlock] = {};
      size_t p = p0;
      for (; p + 2 <= p_end; p += 2, xp += 2 * c_count) {
        for (int c = 0; c < width; ++c) {
          even[c] += xp[c];
          odd[c] += xp[c_count + static_cast<size_t>(c)];
        }
      }
      if (p < p_end) {
        for (int c = 0; c < width; ++c) even[c] += xp[c];
        xp += c_count;
      }
      for (int c = 0; c < width; ++c) {
        const float y = (even[c] + odd[c]) - comp[c];
        const float t = total[c] + y;
        comp[c] = (t - total[c]) - y;
        total[c] = t;
      }
    }
    for (int c = 0; c < width; ++c) out[c0 + c] = total[c] / static_cast<float>(pixels);
  }
}

}  // namespace egp::kernels

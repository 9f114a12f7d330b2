#include "kernels/global_avg_pool/global_avg_pool.h"
#include "kernels/internal/math_avx2.h"

namespace egp::kernels {
namespace {

constexpr size_t kPixelBlock = 64;  // pixels summed in plain float before the compensated add

// Means of kVecs vectors of channels starting at x (the last vector masked by `last`). Each block of
// kPixelBlock pixels is summed into two partial sums (even / odd pixels); the block sums are added
// to the total with Kahan compensation, so the error does not grow with h * w.
template <int kVecs>
void pool_block(const float* x, size_t pixels, size_t c_count, float* out, __m256i last) {
  __m256 total[kVecs];
  __m256 comp[kVecs];
  for (int v = 0; v < kVecs; ++v) {
    total[v] = _mm256_setzero_ps();
    comp[v] = _mm256_setzero_ps();
  }
  const float* xp = x;
  for (size_t p0 = 0; p0 < pixels; p0 += kPixelBlock) {
    const size_t p_end = p0 + kPixelBlock < pixels ? p0 + kPixelBlock : pixels;
    __m256 even[kVecs];
    __m256 odd[kVecs];
    for (int v = 0; v < kVecs; ++v) {
      even[v] = _mm256_setzero_ps();
      odd[v] = _mm256_setzero_ps();
    }
    size_t p = p0;
    for (; p + 2 <= p_end; p += 2, xp += 2 * c_count) {
      for (int v = 0; v < kVecs - 1; ++v) {
        even[v] = _mm256_add_ps(even[v], _mm256_loadu_ps(xp + 8 * v));
        odd[v] = _mm256_add_ps(odd[v], _mm256_loadu_ps(xp + c_count + 8 * v));
      }
      even[kVecs - 1] = _mm256_add_ps(even[kVecs - 1], _mm256_maskload_ps(xp + 8 * (kVecs - 1), last));
      odd[kVecs - 1] = _mm256_add_ps(odd[kVecs - 1], _mm256_maskload_ps(xp + c_count + 8 * (kVecs - 1), last));
    }
    if (p < p_end) {
      for (int v = 0; v < kVecs - 1; ++v) even[v] = _mm256_add_ps(even[v], _mm256_loadu_ps(xp + 8 * v));
      even[kVecs - 1] = _mm256_add_ps(even[kVecs - 1], _mm256_maskload_ps(xp + 8 * (kVecs - 1), last));
      xp += c_count;
    }
    for (int v = 0; v < kVecs; ++v) {
      const __m256 y = _mm256_sub_ps(_mm256_add_ps(even[v], odd[v]), comp[v]);
      const __m256 t = _mm256_add_ps(total[v], y);
      comp[v] = _mm256_sub_ps(_mm256_sub_ps(t, total[v]), y);
      total[v] = t;
    }
  }
  const __m256 n = _mm256_set1_ps(static_cast<float>(pixels));
  for (int v = 0; v < kVecs - 1; ++v) _mm256_storeu_ps(out + 8 * v, _mm256_div_ps(total[v], n));
  _mm256_maskstore_ps(out + 8 * (kVecs - 1), last, _mm256_div_ps(total[kVecs - 1], n));
}

}  // namespace

void global_avg_pool_avx2(const float* x, size_t pixels, int channels, float* out, int channel_begin,
                            int channel_end) {
  using namespace internal;
  const size_t c_count = static_cast<size_t>(channels);
  const __m256i full = _mm256_set1_epi32(-1);
  int c = channel_begin;
  for (; c + 32 <= channel_end; c += 32) pool_block<4>(x + c, pixels, c_count, out + c, full);
  for (; c + 8 <= channel_end; c += 8) pool_block<1>(x + c, pixels, c_count, out + c, full);
  if (c < channel_end) {
    pool_block<1>(x + c, pixels, c_count, out + c, tail_mask_avx2(static_cast<size_t>(channel_end - c)));
  }
}

}  // namespace egp::kernels

#include "kernels/global_avg_pool/global_avg_pool.h"
#include "kernels/internal/math_avx512.h"

namespace egp::kernels {
namespace {

constexpr size_t kPixelBlock = 64;  // pixels summed in plain float before the compensated add

// Means of kVecs vectors of channels starting at x (the last vector masked by `last`). Each block of
// kPixelBlock pixels is summed into two partial sums (even / odd pixels); the block sums are added
// to the total with Kahan compensation, so the error does not grow with h * w.
template <int kVecs>
void pool_block(const float* x, size_t pixels, size_t c_count, float* out, __mmask16 last) {
  __m512 total[kVecs];
  __m512 comp[kVecs];
  for (int v = 0; v < kVecs; ++v) {
    total[v] = _mm512_setzero_ps();
    comp[v] = _mm512_setzero_ps();
  }
  const float* xp = x;
  for (size_t p0 = 0; p0 < pixels; p0 += kPixelBlock) {
    const size_t p_end = p0 + kPixelBlock < pixels ? p0 + kPixelBlock : pixels;
    __m512 even[kVecs];
    __m512 odd[kVecs];
    for (int v = 0; v < kVecs; ++v) {
      even[v] = _mm512_setzero_ps();
      odd[v] = _mm512_setzero_ps();
    }
    size_t p = p0;
    for (; p + 2 <= p_end; p += 2, xp += 2 * c_count) {
      for (int v = 0; v < kVecs - 1; ++v) {
        even[v] = _mm512_add_ps(even[v], _mm512_loadu_ps(xp + 16 * v));
        odd[v] = _mm512_add_ps(odd[v], _mm512_loadu_ps(xp + c_count + 16 * v));
      }
      even[kVecs - 1] = _mm512_add_ps(even[kVecs - 1], _mm512_maskz_loadu_ps(last, xp + 16 * (kVecs - 1)));
      odd[kVecs - 1] = _mm512_add_ps(odd[kVecs - 1], _mm512_maskz_loadu_ps(last, xp + c_count + 16 * (kVecs - 1)));
    }
    if (p < p_end) {
      for (int v = 0; v < kVecs - 1; ++v) even[v] = _mm512_add_ps(even[v], _mm512_loadu_ps(xp + 16 * v));
      even[kVecs - 1] = _mm512_add_ps(even[kVecs - 1], _mm512_maskz_loadu_ps(last, xp + 16 * (kVecs - 1)));
      xp += c_count;
    }
    for (int v = 0; v < kVecs; ++v) {
      const __m512 y = _mm512_sub_ps(_mm512_add_ps(even[v], odd[v]), comp[v]);
      const __m512 t = _mm512_add_ps(total[v], y);
      comp[v] = _mm512_sub_ps(_mm512_sub_ps(t, total[v]), y);
      total[v] = t;
    }
  }
  const __m512 n = _mm512_set1_ps(static_cast<float>(pixels));
  for (int v = 0; v < kVecs - 1; ++v) _mm512_storeu_ps(out + 16 * v, _mm512_div_ps(total[v], n));
  _mm512_mask_storeu_ps(out + 16 * (kVecs - 1), last, _mm512_div_ps(total[kVecs - 1], n));
}

}  // namespace

void global_avg_pool_avx512(const float* x, size_t pixels, int channels, float* out, int channel_begin,
                            int channel_end) {
  using namespace internal;
  const size_t c_count = static_cast<size_t>(channels);
  const __mmask16 full = 0xFFFF;
  int c = channel_begin;
  for (; c + 64 <= channel_end; c += 64) pool_block<4>(x + c, pixels, c_count, out + c, full);
  for (; c + 16 <= channel_end; c += 16) pool_block<1>(x + c, pixels, c_count, out + c, full);
  if (c < channel_end) {
    pool_block<1>(x + c, pixels, c_count, out + c, tail_mask_avx512(static_cast<size_t>(channel_end - c)));
  }
}

}  // namespace egp::kernels

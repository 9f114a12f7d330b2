#include "kernels/channel_scale/channel_scale.h"
#include "kernels/internal/math_avx512.h"

namespace egp::kernels {

void channel_scale_avx512(const float* x, const float* scale, float* y, int channels, size_t pixel_begin,
                          size_t pixel_end) {
  using namespace internal;
  const size_t c_count = static_cast<size_t>(channels);
  const size_t c_main = c_count & ~static_cast<size_t>(15);
  const __mmask16 tail = tail_mask_avx512(c_count - c_main);
  const __m512 s_tail = _mm512_maskz_loadu_ps(tail, scale + c_main);
  const float* xp = x + pixel_begin * c_count;
  float* yp = y + pixel_begin * c_count;
  for (size_t p = pixel_begin; p < pixel_end; ++p, xp += c_count, yp += c_count) {
    for (size_t c = 0; c < c_main; c += 16) {
      _mm512_storeu_ps(yp + c, _mm512_mul_ps(_mm512_loadu_ps(xp + c), _mm512_loadu_ps(scale + c)));
    }
    if (tail != 0) _mm512_mask_storeu_ps(yp + c_main, tail, _mm512_mul_ps(_mm512_maskz_loadu_ps(tail, xp + c_main), s_tail));
  }
}

}  // namespace egp::kernels

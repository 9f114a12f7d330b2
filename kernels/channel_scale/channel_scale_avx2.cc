#include "kernels/channel_scale/channel_scale.h"
#include "kernels/internal/math_avx2.h"

namespace egp::kernels {

void channel_scale_avx2(const float* x, const float* scale, float* y, int channels, size_t pixel_begin,
                        size_t pixel_end) {
  using namespace internal;
  const size_t c_count = static_cast<size_t>(channels);
  const size_t c_main = c_count & ~static_cast<size_t>(7);
  const size_t c_rest = c_count - c_main;
  const __m256i tail = tail_mask_avx2(c_rest);
  const __m256 s_tail = _mm256_maskload_ps(scale + c_main, tail);
  const float* xp = x + pixel_begin * c_count;
  float* yp = y + pixel_begin * c_count;
  for (size_t p = pixel_begin; p < pixel_end; ++p, xp += c_count, yp += c_count) {
    for (size_t c = 0; c < c_main; c += 8) {
      _mm256_storeu_ps(yp + c, _mm256_mul_ps(_mm256_loadu_ps(xp + c), _mm256_loadu_ps(scale + c)));
    }
    if (c_rest != 0) _mm256_maskstore_ps(yp + c_main, tail, _mm256_mul_ps(_mm256_maskload_ps(xp + c_main, tail), s_tail));
  }
}

}  // namespace egp::kernels

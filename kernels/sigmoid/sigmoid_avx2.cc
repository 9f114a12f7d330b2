#include "kernels/internal/math_avx2.h"
#include "kernels/sigmoid/sigmoid.h"

namespace egp::kernels {

void sigmoid_avx2(const float* x, float* y, size_t begin, size_t end) {
  using namespace internal;
  size_t i = begin;
  for (; i + 32 <= end; i += 32) {
    const __m256 a = _mm256_loadu_ps(x + i);
    const __m256 b = _mm256_loadu_ps(x + i + 8);
    const __m256 c = _mm256_loadu_ps(x + i + 16);
    const __m256 d = _mm256_loadu_ps(x + i + 24);
    _mm256_storeu_ps(y + i, sigmoid_ps256(a));
    _mm256_storeu_ps(y + i + 8, sigmoid_ps256(b));
    _mm256_storeu_ps(y + i + 16, sigmoid_ps256(c));
    _mm256_storeu_ps(y + i + 24, sigmoid_ps256(d));
  }
  for (; i + 8 <= end; i += 8) _mm256_storeu_ps(y + i, sigmoid_ps256(_mm256_loadu_ps(x + i)));
  if (i < end) {
    const __m256i m = tail_mask_avx2(end - i);
    _mm256_maskstore_ps(y + i, m, sigmoid_ps256(_mm256_maskload_ps(x + i, m)));
  }
}

}  // namespace egp::kernels

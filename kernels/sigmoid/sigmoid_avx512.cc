#include "kernels/internal/math_avx512.h"
#include "kernels/sigmoid/sigmoid.h"

namespace egp::kernels {

void sigmoid_avx512(const float* x, float* y, size_t begin, size_t end) {
  using namespace internal;
  size_t i = begin;
  // Four independent vectors per iteration hide the latency of the exp/divide chain.
  for (; i + 64 <= end; i += 64) {
    const __m512 a = _mm512_loadu_ps(x + i);
    const __m512 b = _mm512_loadu_ps(x + i + 16);
    const __m512 c = _mm512_loadu_ps(x + i + 32);
    const __m512 d = _mm512_loadu_ps(x + i + 48);
    _mm512_storeu_ps(y + i, sigmoid_ps512(a));
    _mm512_storeu_ps(y + i + 16, sigmoid_ps512(b));
    _mm512_storeu_ps(y + i + 32, sigmoid_ps512(c));
    _mm512_storeu_ps(y + i + 48, sigmoid_ps512(d));
  }
  for (; i + 16 <= end; i += 16) _mm512_storeu_ps(y + i, sigmoid_ps512(_mm512_loadu_ps(x + i)));
  if (i < end) {
    const __mmask16 m = tail_mask_avx512(end - i);
    _mm512_mask_storeu_ps(y + i, m, sigmoid_ps512(_mm512_maskz_loadu_ps(m, x + i)));
  }
}

}  // namespace egp::kernels

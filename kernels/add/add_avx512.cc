#include "kernels/add/add.h"
#include "kernels/internal/math_avx512.h"

namespace egp::kernels {
namespace {

template <bool kSwish>
void add_loop(const float* a, const float* b, float* y, size_t begin, size_t end) {
  using namespace internal;
  size_t i = begin;
  for (; i + 32 <= end; i += 32) {
    const __m512 s0 = _mm512_add_ps(_mm512_loadu_ps(a + i), _mm512_loadu_ps(b + i));
    const __m512 s1 = _mm512_add_ps(_mm512_loadu_ps(a + i + 16), _mm512_loadu_ps(b + i + 16));
    _mm512_storeu_ps(y + i, activate_ps512(s0, kSwish));
    _mm512_storeu_ps(y + i + 16, activate_ps512(s1, kSwish));
  }
  for (; i + 16 <= end; i += 16) {
    _mm512_storeu_ps(y + i, activate_ps512(_mm512_add_ps(_mm512_loadu_ps(a + i), _mm512_loadu_ps(b + i)), kSwish));
  }
  if (i < end) {
    const __mmask16 m = tail_mask_avx512(end - i);
    const __m512 s = _mm512_add_ps(_mm512_maskz_loadu_ps(m, a + i), _mm512_maskz_loadu_ps(m, b + i));
    _mm512_mask_storeu_ps(y + i, m, activate_ps512(s, kSwish));
  }
}

}  // namespace

void add_avx512(const float* a, const float* b, float* y, size_t begin, size_t end, Activation act) {
  if (act == Activation::kSwish) {
    add_loop<true>(a, b, y, begin, end);
  } else {
    add_loop<false>(a, b, y, begin, end);
  }
}

}  // namespace egp::kernels

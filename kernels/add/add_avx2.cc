#include "kernels/add/add.h"
#include "kernels/internal/math_avx2.h"

namespace egp::kernels {
namespace {

template <bool kSwish>
void add_loop(const float* a, const float* b, float* y, size_t begin, size_t end) {
  using namespace internal;
  size_t i = begin;
  for (; i + 16 <= end; i += 16) {
    const __m256 s0 = _mm256_add_ps(_mm256_loadu_ps(a + i), _mm256_loadu_ps(b + i));
    const __m256 s1 = _mm256_add_ps(_mm256_loadu_ps(a + i + 8), _mm256_loadu_ps(b + i + 8));
    _mm256_storeu_ps(y + i, activate_ps256(s0, kSwish));
    _mm256_storeu_ps(y + i + 8, activate_ps256(s1, kSwish));
  }
  for (; i + 8 <= end; i += 8) {
    _mm256_storeu_ps(y + i, activate_ps256(_mm256_add_ps(_mm256_loadu_ps(a + i), _mm256_loadu_ps(b + i)), kSwish));
  }
  if (i < end) {
    const __m256i m = tail_mask_avx2(end - i);
    const __m256 s = _mm256_add_ps(_mm256_maskload_ps(a + i, m), _mm256_maskload_ps(b + i, m));
    _mm256_maskstore_ps(y + i, m, activate_ps256(s, kSwish));
  }
}

}  // namespace

void add_avx2(const float* a, const float* b, float* y, size_t begin, size_t end, Activation act) {
  if (act == Activation::kSwish) {
    add_loop<true>(a, b, y, begin, end);
  } else {
    add_loop<false>(a, b, y, begin, end);
  }
}

}  // namespace egp::kernels

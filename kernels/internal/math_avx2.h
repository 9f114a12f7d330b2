// AVX2+FMA exp/sigmoid/swish on 8 floats. Include only from *_avx2.cc files (built with
// -mavx2 -mfma); everything is `static inline` so no ISA-specific code is shared between objects.
#pragma once

#include <immintrin.h>

#include <cstddef>

#include "kernels/internal/exp_constants.h"

namespace egp::kernels::internal {

// Lane mask (all bits set) for the first n lanes, 0 <= n <= 8, for maskload/maskstore.
static inline __m256i tail_mask_avx2(size_t n) {
  return _mm256_cmpgt_epi32(_mm256_set1_epi32(static_cast<int>(n)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
}

// exp(t) for t in [kExpArgMin, kExpArgMax]; NaN in gives NaN out.
static inline __m256 exp_clamped_avx2(__m256 t) {
  __m256 n = _mm256_fmadd_ps(t, _mm256_set1_ps(kExpLog2e), _mm256_set1_ps(kExpMagicBias));
  const __m256 scale = _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_castps_si256(n), 23));
  n = _mm256_sub_ps(n, _mm256_set1_ps(kExpMagicBias));
  __m256 r = _mm256_fnmadd_ps(n, _mm256_set1_ps(kExpLn2Hi), t);
  r = _mm256_fnmadd_ps(n, _mm256_set1_ps(kExpLn2Lo), r);
  __m256 q = _mm256_fmadd_ps(_mm256_set1_ps(kExpC6), r, _mm256_set1_ps(kExpC5));
  q = _mm256_fmadd_ps(q, r, _mm256_set1_ps(kExpC4));
  q = _mm256_fmadd_ps(q, r, _mm256_set1_ps(kExpC3));
  q = _mm256_fmadd_ps(q, r, _mm256_set1_ps(kExpC2));
  q = _mm256_fmadd_ps(q, r, _mm256_set1_ps(kExpC1));
  return _mm256_fmadd_ps(_mm256_mul_ps(scale, r), q, scale);
}

// 1 + exp(-x), with -x clamped. vmaxps/vminps return the second operand when either is NaN, so
// the clamp constants go first to let NaN through.
static inline __m256 one_plus_exp_neg_avx2(__m256 x) {
  __m256 t = _mm256_sub_ps(_mm256_setzero_ps(), x);
  t = _mm256_max_ps(_mm256_set1_ps(kExpArgMin), t);
  t = _mm256_min_ps(_mm256_set1_ps(kExpArgMax), t);
  return _mm256_add_ps(_mm256_set1_ps(1.0f), exp_clamped_avx2(t));
}

static inline __m256 swish_ps256(__m256 x) {
  const __m256 y = _mm256_div_ps(x, one_plus_exp_neg_avx2(x));
  const __m256 under = _mm256_cmp_ps(x, _mm256_set1_ps(kLogisticCutoff), _CMP_LT_OQ);
  return _mm256_andnot_ps(under, y);
}

static inline __m256 sigmoid_ps256(__m256 x) {
  const __m256 y = _mm256_div_ps(_mm256_set1_ps(1.0f), one_plus_exp_neg_avx2(x));
  const __m256 under = _mm256_cmp_ps(x, _mm256_set1_ps(kLogisticCutoff), _CMP_LT_OQ);
  return _mm256_andnot_ps(under, y);
}

static inline __m256 activate_ps256(__m256 x, bool swish) { return swish ? swish_ps256(x) : x; }

// y[i] = swish(x[i]) for i < n, four independent vectors per iteration (the exp/divide chain is
// long; one vector at a time is latency-bound). In place allowed.
static inline void swish_array_avx2(const float* x, float* y, size_t n) {
  size_t i = 0;
  for (; i + 32 <= n; i += 32) {
    const __m256 a = _mm256_loadu_ps(x + i);
    const __m256 b = _mm256_loadu_ps(x + i + 8);
    const __m256 c = _mm256_loadu_ps(x + i + 16);
    const __m256 d = _mm256_loadu_ps(x + i + 24);
    _mm256_storeu_ps(y + i, swish_ps256(a));
    _mm256_storeu_ps(y + i + 8, swish_ps256(b));
    _mm256_storeu_ps(y + i + 16, swish_ps256(c));
    _mm256_storeu_ps(y + i + 24, swish_ps256(d));
  }
  for (; i + 8 <= n; i += 8) _mm256_storeu_ps(y + i, swish_ps256(_mm256_loadu_ps(x + i)));
  if (i < n) {
    const __m256i m = tail_mask_avx2(n - i);
    _mm256_maskstore_ps(y + i, m, swish_ps256(_mm256_maskload_ps(x + i, m)));
  }
}

}  // namespace egp::kernels::internal

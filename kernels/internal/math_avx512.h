// AVX-512F exp/sigmoid/swish on 16 floats. Include only from *_avx512.cc files (built with
// -mavx512f); everything is `static inline` so no ISA-specific code is shared between objects.
#pragma once

// GCC 12 warns about the deliberately uninitialized pass-through operand of its AVX-512 intrinsics
// (_mm512_undefined_ps, GCC bug 105593, fixed in GCC 13 inside the header itself).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <cstddef>

#include "kernels/internal/exp_constants.h"

namespace egp::kernels::internal {

// Mask of the first n lanes, 0 <= n <= 16.
static inline __mmask16 tail_mask_avx512(size_t n) {
  return static_cast<__mmask16>((1u << n) - 1u);
}

// exp(t) for t in [kExpArgMin, kExpArgMax]; NaN in gives NaN out.
static inline __m512 exp_clamped_avx512(__m512 t) {
  __m512 n = _mm512_fmadd_ps(t, _mm512_set1_ps(kExpLog2e), _mm512_set1_ps(kExpMagicBias));
  const __m512 scale = _mm512_castsi512_ps(_mm512_slli_epi32(_mm512_castps_si512(n), 23));
  n = _mm512_sub_ps(n, _mm512_set1_ps(kExpMagicBias));
  __m512 r = _mm512_fnmadd_ps(n, _mm512_set1_ps(kExpLn2Hi), t);
  r = _mm512_fnmadd_ps(n, _mm512_set1_ps(kExpLn2Lo), r);
  __m512 q = _mm512_fmadd_ps(_mm512_set1_ps(kExpC6), r, _mm512_set1_ps(kExpC5));
  q = _mm512_fmadd_ps(q, r, _mm512_set1_ps(kExpC4));
  q = _mm512_fmadd_ps(q, r, _mm512_set1_ps(kExpC3));
  q = _mm512_fmadd_ps(q, r, _mm512_set1_ps(kExpC2));
  q = _mm512_fmadd_ps(q, r, _mm512_set1_ps(kExpC1));
  return _mm512_fmadd_ps(_mm512_mul_ps(scale, r), q, scale);
}

// 1 + exp(-x), with -x clamped. vmaxps/vminps return the second operand when either is NaN, so
// the clamp constants go first to let NaN through.
static inline __m512 one_plus_exp_neg_avx512(__m512 x) {
  __m512 t = _mm512_sub_ps(_mm512_setzero_ps(), x);
  t = _mm512_max_ps(_mm512_set1_ps(kExpArgMin), t);
  t = _mm512_min_ps(_mm512_set1_ps(kExpArgMax), t);
  return _mm512_add_ps(_mm512_set1_ps(1.0f), exp_clamped_avx512(t));
}

static inline __m512 swish_ps512(__m512 x) {
  const __m512 y = _mm512_div_ps(x, one_plus_exp_neg_avx512(x));
  const __mmask16 under = _mm512_cmp_ps_mask(x, _mm512_set1_ps(kLogisticCutoff), _CMP_LT_OQ);
  return _mm512_mask_mov_ps(y, under, _mm512_setzero_ps());
}

static inline __m512 sigmoid_ps512(__m512 x) {
  const __m512 y = _mm512_div_ps(_mm512_set1_ps(1.0f), one_plus_exp_neg_avx512(x));
  const __mmask16 under = _mm512_cmp_ps_mask(x, _mm512_set1_ps(kLogisticCutoff), _CMP_LT_OQ);
  return _mm512_mask_mov_ps(y, under, _mm512_setzero_ps());
}

static inline __m512 activate_ps512(__m512 x, bool swish) { return swish ? swish_ps512(x) : x; }

// y[i] = swish(x[i]) for i < n, four independent vectors per iteration (the exp/divide chain is
// long; one vector at a time is latency-bound). In place allowed.
static inline void swish_array_avx512(const float* x, float* y, size_t n) {
  size_t i = 0;
  for (; i + 64 <= n; i += 64) {
    const __m512 a = _mm512_loadu_ps(x + i);
    const __m512 b = _mm512_loadu_ps(x + i + 16);
    const __m512 c = _mm512_loadu_ps(x + i + 32);
    const __m512 d = _mm512_loadu_ps(x + i + 48);
    _mm512_storeu_ps(y + i, swish_ps512(a));
    _mm512_storeu_ps(y + i + 16, swish_ps512(b));
    _mm512_storeu_ps(y + i + 32, swish_ps512(c));
    _mm512_storeu_ps(y + i + 48, swish_ps512(d));
  }
  for (; i + 16 <= n; i += 16) _mm512_storeu_ps(y + i, swish_ps512(_mm512_loadu_ps(x + i)));
  if (i < n) {
    const __mmask16 m = tail_mask_avx512(n - i);
    _mm512_mask_storeu_ps(y + i, m, swish_ps512(_mm512_maskz_loadu_ps(m, x + i)));
  }
}

}  // namespace egp::kernels::internal

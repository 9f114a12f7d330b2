// exp, sigmoid and swish for the float vocabularies (scalar, AVX2, AVX-512, NEON), written once
// over them; the constants and the error analysis are in exp_constants.h. The fp16 vocabulary
// has its own, shaped for the half range (neon_f16.h). Included by simd.h after the vocabulary.
#pragma once

#include "kernels/simd/exp_constants.h"

namespace egp::kernels::simd {
namespace {

// exp(t) for t in [kExpArgMin, kExpArgMax]; NaN in gives NaN out.
inline Vec exp_clamped(Vec t) {
  Vec n = fma(t, splat(kExpLog2e), splat(kExpMagicBias));
  const Vec scale = pow2_of_biased(n);
  n = sub(n, splat(kExpMagicBias));
  Vec r = fnma(n, splat(kExpLn2Hi), t);
  r = fnma(n, splat(kExpLn2Lo), r);
  Vec q = fma(splat(kExpC6), r, splat(kExpC5));
  q = fma(q, r, splat(kExpC4));
  q = fma(q, r, splat(kExpC3));
  q = fma(q, r, splat(kExpC2));
  q = fma(q, r, splat(kExpC1));
  return fma(mul(scale, r), q, scale);
}

// 1 + exp(-x), with -x clamped into the exp range (NaN stays NaN).
inline Vec one_plus_exp_neg(Vec x) {
  return add(splat(1.0f), exp_clamped(clamp_keep_nan(neg(x), kExpArgMin, kExpArgMax)));
}

inline Vec swish(Vec x) { return zero_below(div(x, one_plus_exp_neg(x)), x, kLogisticCutoff); }
inline Vec sigmoid(Vec x) { return zero_below(div(splat(1.0f), one_plus_exp_neg(x)), x, kLogisticCutoff); }

}  // namespace
}  // namespace egp::kernels::simd

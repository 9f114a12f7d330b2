// Portable scalar exp/sigmoid/swish: the same approximation as the SIMD twins, one float at a time
// (GCC 12 does not vectorise the loops that call them: jump threading duplicates the exp into the
// clamp's branches). Functions are `static inline` on purpose: headers under internal/ are
// included by files built with different ISA flags, and internal linkage keeps the linker from
// merging an AVX-512 copy into a scalar caller.
#pragma once

#include <cstdint>
#include <cstring>

#include "kernels/internal/exp_constants.h"

namespace egp::kernels::internal {

// exp(t) for t in [kExpArgMin, kExpArgMax]; NaN in gives NaN out.
static inline float exp_clamped_scalar(float t) {
  float n = t * kExpLog2e + kExpMagicBias;
  uint32_t bits;
  std::memcpy(&bits, &n, sizeof bits);
  bits <<= 23;
  float scale;
  std::memcpy(&scale, &bits, sizeof scale);
  n -= kExpMagicBias;
  float r = t - n * kExpLn2Hi;
  r = r - n * kExpLn2Lo;
  float q = kExpC6;
  q = q * r + kExpC5;
  q = q * r + kExpC4;
  q = q * r + kExpC3;
  q = q * r + kExpC2;
  q = q * r + kExpC1;
  return (scale * r) * q + scale;
}

// exp(-x) with -x clamped into the exp range; NaN stays NaN (comparisons with NaN are false).
static inline float exp_neg_clamped_scalar(float x) {
  float t = -x;
  t = t < kExpArgMin ? kExpArgMin : t;
  t = t > kExpArgMax ? kExpArgMax : t;
  return exp_clamped_scalar(t);
}

static inline float swish_scalar_value(float x) {
  const float y = x / (1.0f + exp_neg_clamped_scalar(x));
  return x < kLogisticCutoff ? 0.0f : y;
}

static inline float sigmoid_scalar_value(float x) {
  const float y = 1.0f / (1.0f + exp_neg_clamped_scalar(x));
  return x < kLogisticCutoff ? 0.0f : y;
}

// max that propagates NaN from either side (std::max and ?: keep the first operand on NaN).
static inline float max_nan_scalar(float m, float v) {
  if (v != v) return v;
  return v > m ? v : m;
}

}  // namespace egp::kernels::internal

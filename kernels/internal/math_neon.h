// ARM64 NEON exp/sigmoid/swish on 4 floats. Include only from *_neon.cc files; everything is
// `static inline` so no ISA-specific code is shared between objects.
#pragma once

#include <arm_neon.h>

#include <cstddef>

#include "kernels/internal/exp_constants.h"

namespace egp::kernels::internal {

// Loads n < 4 floats (the rest of the lanes are 0) / stores the first n lanes.
static inline float32x4_t load_partial_neon(const float* p, size_t n) {
  float tmp[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  for (size_t i = 0; i < n; ++i) tmp[i] = p[i];
  return vld1q_f32(tmp);
}

static inline void store_partial_neon(float* p, float32x4_t v, size_t n) {
  float tmp[4];
  vst1q_f32(tmp, v);
  for (size_t i = 0; i < n; ++i) p[i] = tmp[i];
}

// exp(t) for t in [kExpArgMin, kExpArgMax]; NaN in gives NaN out.
static inline float32x4_t exp_clamped_neon(float32x4_t t) {
  float32x4_t n = vfmaq_f32(vdupq_n_f32(kExpMagicBias), t, vdupq_n_f32(kExpLog2e));
  const float32x4_t scale = vreinterpretq_f32_s32(vshlq_n_s32(vreinterpretq_s32_f32(n), 23));
  n = vsubq_f32(n, vdupq_n_f32(kExpMagicBias));
  float32x4_t r = vfmsq_f32(t, n, vdupq_n_f32(kExpLn2Hi));
  r = vfmsq_f32(r, n, vdupq_n_f32(kExpLn2Lo));
  float32x4_t q = vfmaq_f32(vdupq_n_f32(kExpC5), vdupq_n_f32(kExpC6), r);
  q = vfmaq_f32(vdupq_n_f32(kExpC4), q, r);
  q = vfmaq_f32(vdupq_n_f32(kExpC3), q, r);
  q = vfmaq_f32(vdupq_n_f32(kExpC2), q, r);
  q = vfmaq_f32(vdupq_n_f32(kExpC1), q, r);
  return vfmaq_f32(scale, vmulq_f32(scale, r), q);
}

// 1 + exp(-x), with -x clamped (FMAX/FMIN propagate NaN).
static inline float32x4_t one_plus_exp_neg_neon(float32x4_t x) {
  float32x4_t t = vnegq_f32(x);
  t = vmaxq_f32(t, vdupq_n_f32(kExpArgMin));
  t = vminq_f32(t, vdupq_n_f32(kExpArgMax));
  return vaddq_f32(vdupq_n_f32(1.0f), exp_clamped_neon(t));
}

static inline float32x4_t swish_f32x4(float32x4_t x) {
  const float32x4_t y = vdivq_f32(x, one_plus_exp_neg_neon(x));
  const uint32x4_t under = vcltq_f32(x, vdupq_n_f32(kLogisticCutoff));
  return vreinterpretq_f32_u32(vbicq_u32(vreinterpretq_u32_f32(y), under));
}

static inline float32x4_t sigmoid_f32x4(float32x4_t x) {
  const float32x4_t y = vdivq_f32(vdupq_n_f32(1.0f), one_plus_exp_neg_neon(x));
  const uint32x4_t under = vcltq_f32(x, vdupq_n_f32(kLogisticCutoff));
  return vreinterpretq_f32_u32(vbicq_u32(vreinterpretq_u32_f32(y), under));
}

static inline float32x4_t activate_f32x4(float32x4_t x, bool swish) { return swish ? swish_f32x4(x) : x; }

// y[i] = swish(x[i]) for i < n, four independent vectors per iteration (the exp/divide chain is
// long; one vector at a time is latency-bound). In place allowed.
static inline void swish_array_neon(const float* x, float* y, size_t n) {
  size_t i = 0;
  for (; i + 16 <= n; i += 16) {
    const float32x4_t a = vld1q_f32(x + i);
    const float32x4_t b = vld1q_f32(x + i + 4);
    const float32x4_t c = vld1q_f32(x + i + 8);
    const float32x4_t d = vld1q_f32(x + i + 12);
    vst1q_f32(y + i, swish_f32x4(a));
    vst1q_f32(y + i + 4, swish_f32x4(b));
    vst1q_f32(y + i + 8, swish_f32x4(c));
    vst1q_f32(y + i + 12, swish_f32x4(d));
  }
  for (; i + 4 <= n; i += 4) vst1q_f32(y + i, swish_f32x4(vld1q_f32(x + i)));
  if (i < n) store_partial_neon(y + i, swish_f32x4(load_partial_neon(x + i, n - i)), n - i);
}

// NaN-propagating max: FMAX returns NaN when either input is NaN.
static inline float32x4_t max_nan_neon(float32x4_t a, float32x4_t b) { return vmaxq_f32(a, b); }

}  // namespace egp::kernels::internal

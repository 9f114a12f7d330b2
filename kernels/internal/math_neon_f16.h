// ARMv8.2 FP16 NEON helpers for the *_f16_neon.cc twins (built with +fp16; they only run where
// fp16_arithmetic_available()). Storage is IEEE half bits (uint16_t); all arithmetic, the
// activations' exp included, runs on 8 half lanes (the point of fp16: half the instructions of
// the fp32 twins per element).
#pragma once

#include <arm_neon.h>

#include <cstddef>
#include <cstdint>


namespace egp::kernels::internal {

static inline float16x8_t load_f16x8(const uint16_t* p) { return vreinterpretq_f16_u16(vld1q_u16(p)); }
static inline void store_f16x8(uint16_t* p, float16x8_t v) { vst1q_u16(p, vreinterpretq_u16_f16(v)); }

// n < 8 halves (the other lanes are 0) / the first n lanes.
static inline float16x8_t load_partial_f16x8(const uint16_t* p, size_t n) {
  uint16_t tmp[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (size_t i = 0; i < n; ++i) tmp[i] = p[i];
  return load_f16x8(tmp);
}

static inline void store_partial_f16x8(uint16_t* p, float16x8_t v, size_t n) {
  uint16_t tmp[8];
  store_f16x8(tmp, v);
  for (size_t i = 0; i < n; ++i) p[i] = tmp[i];
}

// exp(z) for z <= 0 in half arithmetic (0 below -17.3, where it rounds to 0 anyway; NaN stays
// NaN). n = round(z log2 e); r = z - n ln2 by Cody-Waite (ln2 = 0.6875 + 0.0056471806: n * 0.6875
// and z - n * 0.6875 are exact in half, so r keeps z's absolute precision: scaling z by log2 e
// in half first would lose it for |z| > 1); e^r by its degree-4 Taylor polynomial (|r| <= 0.353:
// truncation 4.6e-5 relative, a tenth of a half ulp); 2^n as two normal-half factors, since 2^n
// below 2^-14 is subnormal and no single exponent field holds it.
static inline float16x8_t exp_nonpositive_f16x8(float16x8_t z) {
  z = vmaxq_f16(z, vdupq_n_f16(static_cast<float16_t>(-17.3f)));
  const float16x8_t n = vrndnq_f16(vmulq_f16(z, vdupq_n_f16(static_cast<float16_t>(1.442695f))));
  float16x8_t r = vfmsq_f16(z, n, vdupq_n_f16(static_cast<float16_t>(0.6875f)));
  r = vfmsq_f16(r, n, vdupq_n_f16(static_cast<float16_t>(0.0056471806f)));
  const float16x8_t one = vdupq_n_f16(static_cast<float16_t>(1.0f));
  float16x8_t p = vfmaq_f16(vdupq_n_f16(static_cast<float16_t>(1.0f / 6)), vdupq_n_f16(static_cast<float16_t>(1.0f / 24)), r);
  p = vfmaq_f16(vdupq_n_f16(static_cast<float16_t>(0.5f)), p, r);
  p = vfmaq_f16(one, p, r);
  p = vfmaq_f16(one, p, r);
  const int16x8_t ni = vcvtq_s16_f16(n);  // NaN gives 0; p carries the NaN
  const int16x8_t n1 = vmaxq_s16(ni, vdupq_n_s16(-14));
  const int16x8_t n2 = vsubq_s16(ni, n1);  // -11..0
  const float16x8_t s1 = vreinterpretq_f16_s16(vshlq_n_s16(vaddq_s16(n1, vdupq_n_s16(15)), 10));
  const float16x8_t s2 = vreinterpretq_f16_s16(vshlq_n_s16(vaddq_s16(n2, vdupq_n_s16(15)), 10));
  return vmulq_f16(vmulq_f16(p, s1), s2);
}

// sigmoid(x) = (x >= 0 ? 1 : e) / (1 + e) with e = exp(-|x|) in (0, 1]: nothing overflows, and
// sigmoid(+-inf) = 1, 0. Within 3 half ulps of the double reference (f16_kernels_test.cc).
static inline float16x8_t sigmoid_f16x8(float16x8_t x) {
  const float16x8_t e = exp_nonpositive_f16x8(vnegq_f16(vabsq_f16(x)));
  const float16x8_t one = vdupq_n_f16(static_cast<float16_t>(1.0f));
  const float16x8_t numerator = vbslq_f16(vcgezq_f16(x), one, e);  // NaN takes e, itself NaN
  return vdivq_f16(numerator, vaddq_f16(one, e));
}

// x * sigmoid(x); 0 below -24, where the true value rounds to 0 in half (and -inf * 0 would be NaN).
static inline float16x8_t swish_f16x8(float16x8_t x) {
  const float16x8_t y = vmulq_f16(x, sigmoid_f16x8(x));
  const uint16x8_t under = vcltq_f16(x, vdupq_n_f16(static_cast<float16_t>(-24.0f)));
  return vreinterpretq_f16_u16(vbicq_u16(vreinterpretq_u16_f16(y), under));
}

static inline float16x8_t activate_f16x8(float16x8_t x, bool swish) { return swish ? swish_f16x8(x) : x; }

// y[i] = f(x[i]) for i < n, two vectors per iteration; in place allowed.
template <float16x8_t (*F)(float16x8_t)>
static inline void map_f16_neon(const uint16_t* x, uint16_t* y, size_t n) {
  size_t i = 0;
  for (; i + 16 <= n; i += 16) {
    const float16x8_t a = load_f16x8(x + i);
    const float16x8_t b = load_f16x8(x + i + 8);
    store_f16x8(y + i, F(a));
    store_f16x8(y + i + 8, F(b));
  }
  for (; i + 8 <= n; i += 8) store_f16x8(y + i, F(load_f16x8(x + i)));
  if (i < n) store_partial_f16x8(y + i, F(load_partial_f16x8(x + i, n - i)), n - i);
}

}  // namespace egp::kernels::internal

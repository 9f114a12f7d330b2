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

static inline float16x8_t f16x8_const(float v) { return vdupq_n_f16(static_cast<float16_t>(v)); }

// exp(-|x|) * 2^14 in half arithmetic, the building block of sigmoid and swish, in as few
// instructions as the half range allows. With a = min(|x|, 20):
//   n = -round(a log2 e) in [-29, 0], by the magic-bias trick: b = 1565 - a log2 e rounds to an
//     integer (halves in [1024, 2048) are the integers), and b's low six bits are n + 29;
//   r = a + n ln2 by Cody-Waite (ln2 = 0.6875 + 0.0056458: n * 0.6875 is exact and a + n * 0.6875
//     a short multiple of a's ulp, so r keeps a's absolute precision), |r| <= 0.36;
//   exp(-r) = 1 - m, m = r - r^2 (c2 + c3 r) (fitted for relative error on |r| <= 0.36: 1.5e-4
//     with the coefficients in half, a third of the half rounding unit);
//   2^(n + 14) is a normal half for n >= -28, and shifting b's bits left by 10 builds it: n + 29
//     lands in the exponent field. At a = 20, n = -29: the field is 0 and E exactly 0 (the
//     true exp(-20) = 2e-9 rounds to 0 in half anyway). Scaling by 2^14 instead of using a
//     subnormal 2^n keeps one exponent for every n; the callers divide by 2^14 + E, not 1 + e.
// NaN in gives NaN E; E <= 2^14.
struct ExpArgF16 {
  float16x8_t a;  // min(|x|, 20)
  float16x8_t e;  // exp(-a) * 2^14
};

static inline ExpArgF16 exp_neg_abs_scaled_f16x8(float16x8_t x) {
  const float16x8_t a = vminq_f16(vabsq_f16(x), f16x8_const(20.0f));
  const float16x8_t magic = f16x8_const(1565.0f);
  const float16x8_t b = vfmsq_f16(magic, a, f16x8_const(1.442695f));
  const float16x8_t n = vsubq_f16(b, magic);
  float16x8_t r = vfmaq_f16(a, n, f16x8_const(0.6875f));
  r = vfmaq_f16(r, n, f16x8_const(0.0056471806f));
  // -(c2 + c3 r) with the signs in the constants: written as r - r^2 c, the compiler negates r^2
  const float16x8_t minus_c = vfmaq_f16(f16x8_const(-0.50439453125f), r, f16x8_const(0.1668701171875f));
  const float16x8_t m = vfmaq_f16(r, vmulq_f16(r, r), minus_c);
  const float16x8_t scale = vreinterpretq_f16_s16(vshlq_n_s16(vreinterpretq_s16_f16(b), 10));
  return {a, vfmsq_f16(scale, scale, m)};
}

// sigmoid(x) = (x >= 0 ? 1 : e) / (1 + e) with e = exp(-|x|) in (0, 1], numerator and
// denominator times 2^14: nothing overflows, sigmoid(+-inf) = 1, 0 (0 below -20, where the true
// value rounds to 0 in half), NaN stays NaN (it takes the e side). Within 3 half ulps + 2^-20 of
// the double reference (f16_kernels_test.cc).
static inline float16x8_t sigmoid_f16x8(float16x8_t x) {
  const ExpArgF16 e = exp_neg_abs_scaled_f16x8(x);
  const float16x8_t two14 = f16x8_const(16384.0f);
  return vdivq_f16(vbslq_f16(vcgezq_f16(x), two14, e.e), vaddq_f16(two14, e.e));
}

// x * sigmoid(x) = (x >= 0 ? x : 0) - f with f = a e / (1 + e) (a = |x|): x / (1 + e) = x - f
// for x >= 0 (f <= x / 2, so the difference keeps f's relative precision), x e / (1 + e) = -f
// below. f is a E / (2^14 + E) (a E <= 2^14 max(a exp(-a)) = 6028: no overflow); it is 0 below
// -20 (E = 0 there; the true value rounds to 0 in half) and for -inf, +inf gives +inf, NaN stays
// NaN. Results below 2^-14 are rounded once, by the divide.
static inline float16x8_t swish_f16x8(float16x8_t x) {
  const ExpArgF16 e = exp_neg_abs_scaled_f16x8(x);
  const float16x8_t f = vdivq_f16(vmulq_f16(e.a, e.e), vaddq_f16(f16x8_const(16384.0f), e.e));
  const float16x8_t positive = vreinterpretq_f16_u16(vandq_u16(vcgezq_f16(x), vreinterpretq_u16_f16(x)));
  return vsubq_f16(positive, f);
}

static inline float16x8_t activate_f16x8(float16x8_t x, bool swish) { return swish ? swish_f16x8(x) : x; }

// y[i] = f(x[i]) for i < n, four vectors per iteration; in place allowed.
template <float16x8_t (*F)(float16x8_t)>
static inline void map_f16_neon(const uint16_t* x, uint16_t* y, size_t n) {
  for (; n >= 32; n -= 32, x += 32, y += 32) {
    const float16x8_t a = load_f16x8(x), b = load_f16x8(x + 8), c = load_f16x8(x + 16), d = load_f16x8(x + 24);
    store_f16x8(y, F(a));
    store_f16x8(y + 8, F(b));
    store_f16x8(y + 16, F(c));
    store_f16x8(y + 24, F(d));
  }
  for (; n >= 8; n -= 8, x += 8, y += 8) store_f16x8(y, F(load_f16x8(x)));
  if (n > 0) store_partial_f16x8(y, F(load_partial_f16x8(x, n)), n);
}

}  // namespace egp::kernels::internal

// The SIMD vocabulary on ARMv8.2 FP16 NEON: storage is IEEE half bits (uint16_t), 8 half lanes
// per vector, and all arithmetic, the activations' exp included, runs in half (the point of fp16:
// half the instructions of the fp32 build per element). Sums that need range (global_average_pool)
// widen to fp32. Included only through simd.h, by sources built with +fp16 that only run where
// fp16_arithmetic_available(); anonymous namespace as in avx2.h.
#pragma once

#include <arm_neon.h>

#include <cstddef>
#include <cstdint>

#include "kernels/simd/exp_constants.h"

namespace egp::kernels::simd {
namespace {

using Elem = uint16_t;
using Vec = float16x8_t;
inline constexpr size_t kWidth = 8;

inline Vec load(const Elem* p) { return vreinterpretq_f16_u16(vld1q_u16(p)); }
inline void store(Elem* p, Vec v) { vst1q_u16(p, vreinterpretq_u16_f16(v)); }

inline Vec splat(float v) { return vdupq_n_f16(static_cast<float16_t>(v)); }
inline Vec zero() { return vdupq_n_f16(static_cast<float16_t>(0.0f)); }
inline Vec add(Vec a, Vec b) { return vaddq_f16(a, b); }
inline Vec sub(Vec a, Vec b) { return vsubq_f16(a, b); }
inline Vec mul(Vec a, Vec b) { return vmulq_f16(a, b); }
inline Vec div(Vec a, Vec b) { return vdivq_f16(a, b); }
inline Vec fma(Vec a, Vec b, Vec c) { return vfmaq_f16(c, a, b); }
inline Vec max(Vec a, Vec b) { return vmaxq_f16(a, b); }  // FMAX: NaN if either is NaN


// fp32 sums of halves: a half accumulator would lose the small terms of a 64x64 map.
struct Acc {
  float32x4_t lo, hi;
};
inline Acc widen(Vec v) { return {vcvt_f32_f16(vget_low_f16(v)), vcvt_high_f32_f16(v)}; }
inline Acc add(Acc a, Acc b) { return {vaddq_f32(a.lo, b.lo), vaddq_f32(a.hi, b.hi)}; }
inline Acc sub(Acc a, Acc b) { return {vsubq_f32(a.lo, b.lo), vsubq_f32(a.hi, b.hi)}; }
inline Vec mean_of(Acc sum, float count) {
  const float32x4_t inv = vdupq_n_f32(1.0f / count);
  return vcvt_high_f16_f32(vcvt_f16_f32(vmulq_f32(sum.lo, inv)), vmulq_f32(sum.hi, inv));
}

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

inline ExpArgF16 exp_neg_abs_scaled(float16x8_t x) {
  const float16x8_t a = vminq_f16(vabsq_f16(x), splat(20.0f));
  const float16x8_t magic = splat(1565.0f);
  const float16x8_t b = vfmsq_f16(magic, a, splat(1.442695f));
  const float16x8_t n = vsubq_f16(b, magic);
  float16x8_t r = vfmaq_f16(a, n, splat(0.6875f));
  r = vfmaq_f16(r, n, splat(0.0056471806f));
  // -(c2 + c3 r) with the signs in the constants: written as r - r^2 c, the compiler negates r^2
  const float16x8_t minus_c = vfmaq_f16(splat(-0.50439453125f), r, splat(0.1668701171875f));
  const float16x8_t m = vfmaq_f16(r, vmulq_f16(r, r), minus_c);
  const float16x8_t scale = vreinterpretq_f16_s16(vshlq_n_s16(vreinterpretq_s16_f16(b), 10));
  return {a, vfmsq_f16(scale, scale, m)};
}

// sigmoid(x) = (x >= 0 ? 1 : e) / (1 + e) with e = exp(-|x|) in (0, 1], numerator and
// denominator times 2^14: nothing overflows, sigmoid(+-inf) = 1, 0 (0 below -20, where the true
// value rounds to 0 in half), NaN stays NaN (it takes the e side). Within 3 half ulps + 2^-20 of
// the double reference (tests/kernels/f16_kernels_test.cc).
inline float16x8_t sigmoid(float16x8_t x) {
  const ExpArgF16 e = exp_neg_abs_scaled(x);
  const float16x8_t two14 = splat(16384.0f);
  return vdivq_f16(vbslq_f16(vcgezq_f16(x), two14, e.e), vaddq_f16(two14, e.e));
}

// x * sigmoid(x) = (x >= 0 ? x : 0) - f with f = a e / (1 + e) (a = |x|): x / (1 + e) = x - f
// for x >= 0 (f <= x / 2, so the difference keeps f's relative precision), x e / (1 + e) = -f
// below. f is a E / (2^14 + E) (a E <= 2^14 max(a exp(-a)) = 6028: no overflow); it is 0 below
// -20 (E = 0 there; the true value rounds to 0 in half) and for -inf, +inf gives +inf, NaN stays
// NaN. Results below 2^-14 are rounded once, by the divide.
inline float16x8_t swish(float16x8_t x) {
  const ExpArgF16 e = exp_neg_abs_scaled(x);
  const float16x8_t f = vdivq_f16(vmulq_f16(e.a, e.e), vaddq_f16(splat(16384.0f), e.e));
  const float16x8_t positive = vreinterpretq_f16_u16(vandq_u16(vcgezq_f16(x), vreinterpretq_u16_f16(x)));
  return vsubq_f16(positive, f);
}

}  // namespace
}  // namespace egp::kernels::simd

#include "kernels/simd/nan_propagating_max.h"
#include "kernels/simd/stack_tail.h"

// Constants of the vectorised exp used by swish and sigmoid (all ISAs share them, so every
// build rounds the same way).
//
// exp(t) for t in [kExpArgMin, kExpArgMax]:
//   n = round(t / ln2)  (via the magic-bias trick: the low bits of t*log2(e) + kExpMagicBias are n + 127)
//   r = t - n*ln2       (Cody-Waite: ln2 = kExpLn2Hi + kExpLn2Lo, n*kExpLn2Hi is exact for |n| < 2^9)
//   exp(t) = 2^n * (1 + r*q(r)),  q(r) = c1 + c2 r + ... + c6 r^5
// q was fitted for minimum relative error on [-ln2/2, ln2/2] (Lawson-weighted least squares,
// coefficients rounded to float): max relative error of the polynomial 2.0e-8 before rounding of
// the evaluation. The clamp keeps 2^n a normal number, so no overflow, no denormal scale.
#pragma once

namespace egp::kernels::simd {

constexpr float kExpLog2e = 0x1.715476p+0f;      // log2(e)
constexpr float kExpMagicBias = 0x1.8000fep+23f;  // 1.5 * 2^23 + 127
constexpr float kExpLn2Hi = 0x1.62e4p-1f;         // 0.693145751953125, 12 significant bits
constexpr float kExpLn2Lo = 0x1.7f7d1cp-20f;      // ln2 - kExpLn2Hi
constexpr float kExpC1 = 0x1.0p+0f;
constexpr float kExpC2 = 0x1.fffffcp-2f;
constexpr float kExpC3 = 0x1.55541ap-3f;
constexpr float kExpC4 = 0x1.555822p-5f;
constexpr float kExpC5 = 0x1.126782p-7f;
constexpr float kExpC6 = 0x1.6ae730p-10f;

// Range of the exp argument after clamping: n stays in [-126, 127].
constexpr float kExpArgMin = -87.0f;
constexpr float kExpArgMax = 88.0f;

// Below this input, swish and sigmoid return 0 (the true values are < 6e-37 in magnitude). This
// also gives swish(-inf) = 0 instead of -inf * 0 = NaN.
constexpr float kLogisticCutoff = -88.0f;

}  // namespace egp::kernels::simd

namespace egp::kernels::simd {

// Special values as compile-time constants (ISA-flagged files avoid std:: inline functions, see
// math_scalar.h).
constexpr float kPosInf = __builtin_huge_valf();
constexpr float kQuietNan = __builtin_nanf("");

}  // namespace egp::kernels::simd

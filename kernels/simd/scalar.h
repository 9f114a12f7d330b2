// The SIMD vocabulary in portable C++: a "vector" is one float, so every op keeps the structure of
// its SIMD builds; vectorising the plain loops and the Sixteen pack (simd.h) for the baseline ISA
// is left to the compiler. The exp approximation is the SIMD one, so every build rounds
// the same way. Included only through simd.h; anonymous namespace as in avx2.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "kernels/simd/exp_constants.h"

namespace egp::kernels::simd {
namespace {

using Elem = float;
using Vec = float;
inline constexpr size_t kWidth = 1;

inline Vec load(const Elem* p) { return *p; }
inline void store(Elem* p, Vec v) { *p = v; }

inline Vec splat(float s) { return s; }
inline Vec zero() { return 0.0f; }
inline Vec add(Vec a, Vec b) { return a + b; }
inline Vec sub(Vec a, Vec b) { return a - b; }
inline Vec neg(Vec a) { return -a; }
inline Vec mul(Vec a, Vec b) { return a * b; }
inline Vec div(Vec a, Vec b) { return a / b; }
inline Vec fma(Vec a, Vec b, Vec c) { return a * b + c; }   // fused only where the compiler contracts it
inline Vec fnma(Vec a, Vec b, Vec c) { return c - a * b; }
// NaN from either side wins (std::max and ?: keep the first operand on NaN).
inline Vec max(Vec a, Vec b) { return b != b ? b : (b > a ? b : a); }
inline Vec min(Vec a, Vec b) { return b != b ? b : (b < a ? b : a); }

inline Vec clamp_keep_nan(Vec t, float lo, float hi) {  // comparisons with NaN are false
  t = t < lo ? lo : t;
  return t > hi ? hi : t;
}
inline Vec pow2_of_biased(Vec n) {
  uint32_t bits;
  std::memcpy(&bits, &n, sizeof bits);
  bits <<= 23;
  std::memcpy(&n, &bits, sizeof bits);
  return n;
}
inline Vec zero_below(Vec y, Vec x, float cutoff) { return x < cutoff ? 0.0f : y; }

using Acc = Vec;
inline Acc widen(Vec v) { return v; }
inline Vec mean_of(Acc sum, float count) { return sum / count; }

}  // namespace
}  // namespace egp::kernels::simd

#include "kernels/simd/nan_propagating_max.h"
#include "kernels/simd/stack_tail.h"

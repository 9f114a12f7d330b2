// The SIMD vocabulary in portable C++: a "vector" of 4 floats worked lane by lane, so every op
// keeps the structure of its SIMD builds and the compiler may still vectorise the lane loops for
// the baseline ISA. The exp approximation is the SIMD one, so every build rounds the same way.
// Included only through simd.h; anonymous namespace as in avx2.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "kernels/simd/exp_constants.h"

namespace egp::kernels::simd {
namespace {

using Elem = float;
inline constexpr size_t kWidth = 4;
struct Vec {
  float lane[kWidth];
};

template <class F>
inline Vec each(Vec a, Vec b, F f) {
  Vec r;
  for (size_t i = 0; i < kWidth; ++i) r.lane[i] = f(a.lane[i], b.lane[i]);
  return r;
}

inline Vec load(const Elem* p) {
  Vec v;
  std::memcpy(v.lane, p, sizeof v.lane);
  return v;
}
inline void store(Elem* p, Vec v) { std::memcpy(p, v.lane, sizeof v.lane); }

inline Vec splat(float s) {
  Vec v;
  for (float& x : v.lane) x = s;
  return v;
}
inline Vec zero() { return splat(0.0f); }
inline Vec add(Vec a, Vec b) { return each(a, b, [](float x, float y) { return x + y; }); }
inline Vec sub(Vec a, Vec b) { return each(a, b, [](float x, float y) { return x - y; }); }
inline Vec neg(Vec a) { return sub(zero(), a); }
inline Vec mul(Vec a, Vec b) { return each(a, b, [](float x, float y) { return x * y; }); }
inline Vec div(Vec a, Vec b) { return each(a, b, [](float x, float y) { return x / y; }); }
inline Vec fma(Vec a, Vec b, Vec c) {  // a * b + c (fused only where the compiler contracts it)
  Vec r;
  for (size_t i = 0; i < kWidth; ++i) r.lane[i] = a.lane[i] * b.lane[i] + c.lane[i];
  return r;
}
inline Vec fnma(Vec a, Vec b, Vec c) {  // c - a * b
  Vec r;
  for (size_t i = 0; i < kWidth; ++i) r.lane[i] = c.lane[i] - a.lane[i] * b.lane[i];
  return r;
}
// NaN from either side wins (std::max and ?: keep the first operand on NaN).
inline float max_keep_nan(float m, float v) { return v != v ? v : (v > m ? v : m); }
inline Vec max(Vec a, Vec b) { return each(a, b, max_keep_nan); }
inline Vec min(Vec a, Vec b) { return each(a, b, [](float x, float y) { return y != y ? y : (y < x ? y : x); }); }


inline Vec clamp_keep_nan(Vec t, float lo, float hi) {  // comparisons with NaN are false
  for (float& x : t.lane) {
    x = x < lo ? lo : x;
    x = x > hi ? hi : x;
  }
  return t;
}
inline Vec pow2_of_biased(Vec n) {
  for (float& x : n.lane) {
    uint32_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    bits <<= 23;
    std::memcpy(&x, &bits, sizeof bits);
  }
  return n;
}
inline Vec zero_below(Vec y, Vec x, float cutoff) {
  for (size_t i = 0; i < kWidth; ++i) y.lane[i] = x.lane[i] < cutoff ? 0.0f : y.lane[i];
  return y;
}

using Acc = Vec;
inline Acc widen(Vec v) { return v; }
inline Vec mean_of(Acc sum, float count) { return div(sum, splat(count)); }

}  // namespace
}  // namespace egp::kernels::simd

#include "kernels/simd/nan_propagating_max.h"
#include "kernels/simd/stack_tail.h"

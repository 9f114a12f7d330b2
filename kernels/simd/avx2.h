// The SIMD vocabulary on AVX2+FMA: 8 floats per vector. Included only through simd.h, by sources
// compiled with -mavx2 -mfma. Everything sits in an anonymous namespace, so no code built with
// these flags is shared with (or merged by the linker into) an object built for another ISA.
#pragma once

#include <immintrin.h>

#include <cstddef>

#include "kernels/simd/exp_constants.h"

namespace egp::kernels::simd {
namespace {

using Elem = float;  // what memory holds
using Vec = __m256;
inline constexpr size_t kWidth = 8;

// The first n lanes (0 < n < kWidth) of a partial vector.
struct Tail {
  __m256i lanes;
};
inline Tail tail(size_t n) {
  return {_mm256_cmpgt_epi32(_mm256_set1_epi32(static_cast<int>(n)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7))};
}

inline Vec load(const Elem* p) { return _mm256_loadu_ps(p); }
inline void store(Elem* p, Vec v) { _mm256_storeu_ps(p, v); }
inline Vec load(const Elem* p, Tail t) { return _mm256_maskload_ps(p, t.lanes); }  // other lanes 0
inline void store(Elem* p, Vec v, Tail t) { _mm256_maskstore_ps(p, t.lanes, v); }

inline Vec splat(float v) { return _mm256_set1_ps(v); }
inline Vec zero() { return _mm256_setzero_ps(); }
inline Vec add(Vec a, Vec b) { return _mm256_add_ps(a, b); }
inline Vec sub(Vec a, Vec b) { return _mm256_sub_ps(a, b); }
inline Vec neg(Vec a) { return _mm256_sub_ps(_mm256_setzero_ps(), a); }
inline Vec mul(Vec a, Vec b) { return _mm256_mul_ps(a, b); }
inline Vec div(Vec a, Vec b) { return _mm256_div_ps(a, b); }
inline Vec fma(Vec a, Vec b, Vec c) { return _mm256_fmadd_ps(a, b, c); }    // a * b + c
inline Vec fnma(Vec a, Vec b, Vec c) { return _mm256_fnmadd_ps(a, b, c); }  // c - a * b

// max with vmaxps's NaN rule: the second operand when either is NaN. Callers that must propagate
// NaN from both sides track it with NanMask.
inline Vec max(Vec a, Vec b) { return _mm256_max_ps(a, b); }
inline Vec min(Vec a, Vec b) { return _mm256_min_ps(a, b); }

// Lanes where a value was NaN, for pools: max() above may drop a NaN.
struct NanMask {
  Vec lanes;
};
inline constexpr bool kMaxPropagatesNan = false;
inline NanMask no_nan() { return {_mm256_setzero_ps()}; }
inline NanMask nan_of(Vec a, Vec b) { return {_mm256_cmp_ps(a, b, _CMP_UNORD_Q)}; }
inline NanMask either(NanMask a, NanMask b) { return {_mm256_or_ps(a.lanes, b.lanes)}; }
inline Vec with_nan(Vec v, NanMask m) { return _mm256_blendv_ps(v, _mm256_set1_ps(kQuietNan), m.lanes); }

// The exp polynomial's pieces (simd/logistic.h): clamp t into [lo, hi] keeping NaN (the
// constants go first: vmaxps/vminps return the second operand on NaN); 2^n from the low bits
// of the magic-biased n; y where x >= cutoff (or NaN), else 0.
inline Vec clamp_keep_nan(Vec t, float lo, float hi) {
  return _mm256_min_ps(_mm256_set1_ps(hi), _mm256_max_ps(_mm256_set1_ps(lo), t));
}
inline Vec pow2_of_biased(Vec n) { return _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_castps_si256(n), 23)); }
inline Vec zero_below(Vec y, Vec x, float cutoff) {
  return _mm256_andnot_ps(_mm256_cmp_ps(x, _mm256_set1_ps(cutoff), _CMP_LT_OQ), y);
}

// Sums that need more range or precision than Elem (global_average_pool): float here already.
using Acc = Vec;
inline Acc widen(Vec v) { return v; }
inline Vec mean_of(Acc sum, float count) { return _mm256_div_ps(sum, _mm256_set1_ps(count)); }

}  // namespace
}  // namespace egp::kernels::simd

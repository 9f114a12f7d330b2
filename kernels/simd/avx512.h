// The SIMD vocabulary on AVX-512F: 16 floats per vector, masks in k registers. Included only
// through simd.h, by sources compiled with -mavx512f; anonymous namespace as in avx2.h.
#pragma once

// GCC 12 warns about the deliberately uninitialized pass-through operand of its AVX-512 intrinsics
// (_mm512_undefined_ps, GCC bug 105593, fixed in GCC 13 inside the header itself).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <cstddef>

#include "kernels/simd/exp_constants.h"

namespace egp::kernels::simd {
namespace {

using Elem = float;
using Vec = __m512;
inline constexpr size_t kWidth = 16;

struct Tail {
  __mmask16 lanes;
};
inline Tail tail(size_t n) { return {static_cast<__mmask16>((1u << n) - 1u)}; }

inline Vec load(const Elem* p) { return _mm512_loadu_ps(p); }
inline void store(Elem* p, Vec v) { _mm512_storeu_ps(p, v); }
inline Vec load(const Elem* p, Tail t) { return _mm512_maskz_loadu_ps(t.lanes, p); }
inline void store(Elem* p, Vec v, Tail t) { _mm512_mask_storeu_ps(p, t.lanes, v); }

inline Vec splat(float v) { return _mm512_set1_ps(v); }
inline Vec zero() { return _mm512_setzero_ps(); }
inline Vec add(Vec a, Vec b) { return _mm512_add_ps(a, b); }
inline Vec sub(Vec a, Vec b) { return _mm512_sub_ps(a, b); }
inline Vec neg(Vec a) { return _mm512_sub_ps(_mm512_setzero_ps(), a); }
inline Vec mul(Vec a, Vec b) { return _mm512_mul_ps(a, b); }
inline Vec div(Vec a, Vec b) { return _mm512_div_ps(a, b); }
inline Vec fma(Vec a, Vec b, Vec c) { return _mm512_fmadd_ps(a, b, c); }
inline Vec fnma(Vec a, Vec b, Vec c) { return _mm512_fnmadd_ps(a, b, c); }
inline Vec max(Vec a, Vec b) { return _mm512_max_ps(a, b); }  // the second operand on NaN
inline Vec min(Vec a, Vec b) { return _mm512_min_ps(a, b); }

struct NanMask {
  __mmask16 lanes;
};
inline constexpr bool kMaxPropagatesNan = false;
inline NanMask no_nan() { return {0}; }
inline NanMask nan_of(Vec a, Vec b) { return {_mm512_cmp_ps_mask(a, b, _CMP_UNORD_Q)}; }
inline NanMask either(NanMask a, NanMask b) { return {_kor_mask16(a.lanes, b.lanes)}; }
inline Vec with_nan(Vec v, NanMask m) { return _mm512_mask_mov_ps(v, m.lanes, _mm512_set1_ps(kQuietNan)); }

inline Vec clamp_keep_nan(Vec t, float lo, float hi) {
  return _mm512_min_ps(_mm512_set1_ps(hi), _mm512_max_ps(_mm512_set1_ps(lo), t));
}
inline Vec pow2_of_biased(Vec n) { return _mm512_castsi512_ps(_mm512_slli_epi32(_mm512_castps_si512(n), 23)); }
inline Vec zero_below(Vec y, Vec x, float cutoff) {
  return _mm512_mask_mov_ps(y, _mm512_cmp_ps_mask(x, _mm512_set1_ps(cutoff), _CMP_LT_OQ), _mm512_setzero_ps());
}

using Acc = Vec;
inline Acc widen(Vec v) { return v; }
inline Vec mean_of(Acc sum, float count) { return _mm512_div_ps(sum, _mm512_set1_ps(count)); }

}  // namespace
}  // namespace egp::kernels::simd

// The SIMD vocabulary on AArch64 Advanced SIMD: 4 floats per vector (baseline on aarch64, no
// flags). Included only through simd.h; anonymous namespace as in avx2.h.
#pragma once

#include <arm_neon.h>

#include <cstddef>

#include "kernels/simd/exp_constants.h"

namespace egp::kernels::simd {
namespace {

using Elem = float;
using Vec = float32x4_t;
inline constexpr size_t kWidth = 4;

inline Vec load(const Elem* p) { return vld1q_f32(p); }
inline void store(Elem* p, Vec v) { vst1q_f32(p, v); }

inline Vec splat(float v) { return vdupq_n_f32(v); }
inline Vec zero() { return vdupq_n_f32(0.0f); }
inline Vec add(Vec a, Vec b) { return vaddq_f32(a, b); }
inline Vec sub(Vec a, Vec b) { return vsubq_f32(a, b); }
inline Vec neg(Vec a) { return vnegq_f32(a); }
inline Vec mul(Vec a, Vec b) { return vmulq_f32(a, b); }
inline Vec div(Vec a, Vec b) { return vdivq_f32(a, b); }
inline Vec fma(Vec a, Vec b, Vec c) { return vfmaq_f32(c, a, b); }
inline Vec fnma(Vec a, Vec b, Vec c) { return vfmsq_f32(c, a, b); }
inline Vec max(Vec a, Vec b) { return vmaxq_f32(a, b); }  // FMAX: NaN if either is NaN
inline Vec min(Vec a, Vec b) { return vminq_f32(a, b); }


inline Vec clamp_keep_nan(Vec t, float lo, float hi) { return vminq_f32(vmaxq_f32(t, vdupq_n_f32(lo)), vdupq_n_f32(hi)); }
inline Vec pow2_of_biased(Vec n) { return vreinterpretq_f32_s32(vshlq_n_s32(vreinterpretq_s32_f32(n), 23)); }
inline Vec zero_below(Vec y, Vec x, float cutoff) {
  return vreinterpretq_f32_u32(vbicq_u32(vreinterpretq_u32_f32(y), vcltq_f32(x, vdupq_n_f32(cutoff))));
}

using Acc = Vec;
inline Acc widen(Vec v) { return v; }
inline Vec mean_of(Acc sum, float count) { return vdivq_f32(sum, vdupq_n_f32(count)); }

}  // namespace
}  // namespace egp::kernels::simd

#include "kernels/simd/nan_propagating_max.h"
#include "kernels/simd/stack_tail.h"

// The NaN-tracking vocabulary for ISAs whose max() already propagates NaN from either operand
// (NEON's FMAX, the scalar lanes): empty types that cost nothing. Included by those headers
// after their Vec.
#pragma once

namespace egp::kernels::simd {
namespace {

struct NanMask {};
inline constexpr bool kMaxPropagatesNan = true;
inline NanMask no_nan() { return {}; }
inline NanMask nan_of(Vec, Vec) { return {}; }
inline NanMask either(NanMask, NanMask) { return {}; }
inline Vec with_nan(Vec v, NanMask) { return v; }

}  // namespace
}  // namespace egp::kernels::simd

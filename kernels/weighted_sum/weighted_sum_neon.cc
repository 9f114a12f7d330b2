// NEON twin: the structure of weighted_sum_avx512.cc (see there) with 4-float vectors: slices of
// 16 floats (four vectors), then 4, then the last 1-3 channels through small stack copies. FMAX
// propagates NaN, so the pool needs no NaN tracking.
#include <cstddef>

#include "kernels/internal/fuse_sources.h"
#include "kernels/internal/math_neon.h"
#include "kernels/weighted_sum/weighted_sum.h"

namespace egp::kernels {
namespace {

// Slices of one vector (kLanes <= 4 valid lanes) or four full vectors.
template <size_t kLanes>
struct V1 {
  float32x4_t a;
};
struct V4 {
  float32x4_t a, b, c, d;
};

template <size_t kLanes>
inline V1<kLanes> load(const float* p, V1<kLanes>) {
  if (kLanes == 4) return {vld1q_f32(p)};
  return {internal::load_partial_neon(p, kLanes)};
}
inline V4 load(const float* p, V4) { return {vld1q_f32(p), vld1q_f32(p + 4), vld1q_f32(p + 8), vld1q_f32(p + 12)}; }
template <size_t kLanes>
inline void store(float* p, V1<kLanes> v) {
  if (kLanes == 4) {
    vst1q_f32(p, v.a);
  } else {
    internal::store_partial_neon(p, v.a, kLanes);
  }
}
inline void store(float* p, V4 v) {
  vst1q_f32(p, v.a);
  vst1q_f32(p + 4, v.b);
  vst1q_f32(p + 8, v.c);
  vst1q_f32(p + 12, v.d);
}
template <size_t kLanes>
inline V1<kLanes> vmax(V1<kLanes> x, V1<kLanes> y) {
  return {vmaxq_f32(x.a, y.a)};
}
inline V4 vmax(V4 x, V4 y) { return {vmaxq_f32(x.a, y.a), vmaxq_f32(x.b, y.b), vmaxq_f32(x.c, y.c), vmaxq_f32(x.d, y.d)}; }
template <size_t kLanes>
inline V1<kLanes> vmax(V1<kLanes> x, float32x4_t s) {
  return {vmaxq_f32(x.a, s)};
}
inline V4 vmax(V4 x, float32x4_t s) { return {vmaxq_f32(x.a, s), vmaxq_f32(x.b, s), vmaxq_f32(x.c, s), vmaxq_f32(x.d, s)}; }
template <size_t kLanes>
inline V1<kLanes> mul(float32x4_t w, V1<kLanes> v) {
  return {vmulq_f32(w, v.a)};
}
inline V4 mul(float32x4_t w, V4 v) { return {vmulq_f32(w, v.a), vmulq_f32(w, v.b), vmulq_f32(w, v.c), vmulq_f32(w, v.d)}; }
template <size_t kLanes>
inline V1<kLanes> fma(float32x4_t w, V1<kLanes> v, V1<kLanes> acc) {
  return {vfmaq_f32(acc.a, w, v.a)};
}
inline V4 fma(float32x4_t w, V4 v, V4 acc) {
  return {vfmaq_f32(acc.a, w, v.a), vfmaq_f32(acc.b, w, v.b), vfmaq_f32(acc.c, w, v.c), vfmaq_f32(acc.d, w, v.d)};
}

using InputSlice = internal::FuseInputSlice<float>;

template <class V>
inline V column_max(const InputSlice& in, int j, size_t c_count) {
  const size_t off = static_cast<size_t>(j) * c_count;
  return vmax(vmax(load(in.rows[0] + off, V{}), load(in.rows[1] + off, V{})), load(in.rows[2] + off, V{}));
}

template <class V>
inline V input_value(const InputSlice& in, int x, size_t c_count, V& carry) {
  switch (in.transform) {
    case FuseTransform::kIdentity:
      return load(in.base + static_cast<size_t>(x) * c_count, V{});
    case FuseTransform::kUpsample2x:
      return load(in.base + static_cast<size_t>(x / 2) * c_count, V{});
    case FuseTransform::kMaxPool3x3s2:
      break;
  }
  const int j1 = 2 * x - in.pad_left + 1;
  const int j2 = j1 + 1;
  const bool col_padded = (x == 0 && in.pad_left > 0) || j2 >= in.w;
  const V m1 = column_max<V>(in, j1 < in.w ? j1 : in.w - 1, c_count);
  const V m2 = column_max<V>(in, j2 < in.w ? j2 : in.w - 1, c_count);
  const V v = vmax(vmax(carry, m1), m2);
  carry = m2;
  return vmax(v, vdupq_n_f32(col_padded ? 0.0f : in.floor));
}

template <class V>
void fuse_slice(const WeightedSumParams& p, const internal::FusePlan& plan, const internal::FuseRow& row, float* dst,
                size_t c0) {
  const size_t c_count = plan.c_count;
  const int count = plan.count;
  const InputSlice s0 = internal::make_fuse_input_slice(p, plan, row, 0, c0);
  const InputSlice s1 = count > 1 ? internal::make_fuse_input_slice(p, plan, row, 1, c0) : s0;
  const InputSlice s2 = count > 2 ? internal::make_fuse_input_slice(p, plan, row, 2, c0) : s0;
  const float32x4_t w0 = vdupq_n_f32(plan.weight[0]);
  const float32x4_t w1 = vdupq_n_f32(count > 1 ? plan.weight[1] : 0.0f);
  const float32x4_t w2 = vdupq_n_f32(count > 2 ? plan.weight[2] : 0.0f);
  V carry0{}, carry1{}, carry2{};
  if (s0.transform == FuseTransform::kMaxPool3x3s2) carry0 = column_max<V>(s0, 0, c_count);
  if (count > 1 && s1.transform == FuseTransform::kMaxPool3x3s2) carry1 = column_max<V>(s1, 0, c_count);
  if (count > 2 && s2.transform == FuseTransform::kMaxPool3x3s2) carry2 = column_max<V>(s2, 0, c_count);
  float* d = dst + c0;
  for (int x = 0; x < p.out_w; ++x, d += c_count) {
    V acc = mul(w0, input_value<V>(s0, x, c_count, carry0));
    if (count > 1) acc = fma(w1, input_value<V>(s1, x, c_count, carry1), acc);
    if (count > 2) acc = fma(w2, input_value<V>(s2, x, c_count, carry2), acc);
    store(d, acc);
  }
}

}  // namespace

void weighted_sum_neon(const WeightedSumParams& p, float* out, int row_begin, int row_end) {
  using namespace internal;
  const FusePlan plan = make_fuse_plan(p);
  const size_t c_count = plan.c_count;
  const size_t row_size = static_cast<size_t>(p.out_w) * c_count;
  for (int y = row_begin; y < row_end; ++y) {
    const FuseRow row = make_fuse_row(p, plan, y);
    float* dst = out + static_cast<size_t>(y) * row_size;
    size_t c0 = 0;
    for (; c0 + 16 <= c_count; c0 += 16) fuse_slice<V4>(p, plan, row, dst, c0);
    for (; c0 + 4 <= c_count; c0 += 4) fuse_slice<V1<4>>(p, plan, row, dst, c0);
    switch (c_count - c0) {
      case 3:
        fuse_slice<V1<3>>(p, plan, row, dst, c0);
        break;
      case 2:
        fuse_slice<V1<2>>(p, plan, row, dst, c0);
        break;
      case 1:
        fuse_slice<V1<1>>(p, plan, row, dst, c0);
        break;
      default:
        break;
    }
    if (p.activation == Activation::kSwish) swish_array_neon(dst, dst, row_size);
  }
}

}  // namespace egp::kernels

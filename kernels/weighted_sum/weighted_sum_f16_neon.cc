// FP16 twin: the structure of weighted_sum_neon.cc with 8-half vectors: per output row and slice
// of channels (32 halves, then 8, then the last 1-7), each input's row pointers and pool window
// are fixed once, the pool carries the max of its shared window column from one output pixel to
// the next, and the inputs are FMA'd into a half accumulator; swish runs over the finished row.
// FMAX propagates NaN, so the pool needs no NaN tracking.
#include <cstddef>

#include "kernels/internal/fuse_sources.h"
#include "kernels/internal/math_neon_f16.h"
#include "kernels/weighted_sum/weighted_sum.h"

namespace egp::kernels {
namespace {

// kVecs vectors of channels; `lanes` (< 8 only when kVecs == 1) is how many are valid.
template <int kVecs>
struct Slice {
  float16x8_t v[kVecs];
};

template <int kVecs>
inline Slice<kVecs> load(const uint16_t* p, size_t lanes) {
  Slice<kVecs> s;
  if (kVecs == 1 && lanes < 8) {
    s.v[0] = internal::load_partial_f16x8(p, lanes);
  } else {
    for (int k = 0; k < kVecs; ++k) s.v[k] = internal::load_f16x8(p + 8 * k);
  }
  return s;
}

template <int kVecs>
inline void store(uint16_t* p, const Slice<kVecs>& s, size_t lanes) {
  if (kVecs == 1 && lanes < 8) {
    internal::store_partial_f16x8(p, s.v[0], lanes);
  } else {
    for (int k = 0; k < kVecs; ++k) internal::store_f16x8(p + 8 * k, s.v[k]);
  }
}

template <int kVecs>
inline Slice<kVecs> vmax(const Slice<kVecs>& a, const Slice<kVecs>& b) {
  Slice<kVecs> s;
  for (int k = 0; k < kVecs; ++k) s.v[k] = vmaxq_f16(a.v[k], b.v[k]);
  return s;
}

template <int kVecs>
inline Slice<kVecs> vmax(const Slice<kVecs>& a, float16x8_t b) {
  Slice<kVecs> s;
  for (int k = 0; k < kVecs; ++k) s.v[k] = vmaxq_f16(a.v[k], b);
  return s;
}

using InputSlice = internal::FuseInputSlice<uint16_t>;

template <int kVecs>
inline Slice<kVecs> column_max(const InputSlice& in, int j, size_t c_count, size_t lanes) {
  const size_t off = static_cast<size_t>(j) * c_count;
  return vmax(vmax(load<kVecs>(in.rows[0] + off, lanes), load<kVecs>(in.rows[1] + off, lanes)),
              load<kVecs>(in.rows[2] + off, lanes));
}

// T(in) at output column x; for the pool, `carry` holds the max of the window's first column
// (the previous window's last) and is advanced.
template <int kVecs>
inline Slice<kVecs> input_value(const InputSlice& in, int x, size_t c_count, size_t lanes, Slice<kVecs>& carry) {
  switch (in.transform) {
    case FuseTransform::kIdentity:
      return load<kVecs>(in.base + static_cast<size_t>(x) * c_count, lanes);
    case FuseTransform::kUpsample2x:
      return load<kVecs>(in.base + static_cast<size_t>(x / 2) * c_count, lanes);
    case FuseTransform::kMaxPool3x3s2:
      break;
  }
  const int j1 = 2 * x - in.pad_left + 1;
  const int j2 = j1 + 1;
  const bool col_padded = (x == 0 && in.pad_left > 0) || j2 >= in.w;
  const Slice<kVecs> m1 = column_max<kVecs>(in, j1 < in.w ? j1 : in.w - 1, c_count, lanes);
  const Slice<kVecs> m2 = column_max<kVecs>(in, j2 < in.w ? j2 : in.w - 1, c_count, lanes);
  const Slice<kVecs> v = vmax(vmax(carry, m1), m2);
  carry = m2;
  return vmax(v, vdupq_n_f16(static_cast<float16_t>(col_padded ? 0.0f : in.floor)));
}

template <int kVecs>
void fuse_slice(const WeightedSumF16Params& p, const internal::FusePlan& plan, const internal::FuseRowOf<uint16_t>& row,
                uint16_t* dst, size_t c0, size_t lanes) {
  const size_t c_count = plan.c_count;
  const int count = plan.count;
  const InputSlice s0 = internal::make_fuse_input_slice(p, plan, row, 0, c0);
  const InputSlice s1 = count > 1 ? internal::make_fuse_input_slice(p, plan, row, 1, c0) : s0;
  const InputSlice s2 = count > 2 ? internal::make_fuse_input_slice(p, plan, row, 2, c0) : s0;
  const float16x8_t w0 = vdupq_n_f16(static_cast<float16_t>(plan.weight[0]));
  const float16x8_t w1 = vdupq_n_f16(static_cast<float16_t>(count > 1 ? plan.weight[1] : 0.0f));
  const float16x8_t w2 = vdupq_n_f16(static_cast<float16_t>(count > 2 ? plan.weight[2] : 0.0f));
  Slice<kVecs> carry0{}, carry1{}, carry2{};
  if (s0.transform == FuseTransform::kMaxPool3x3s2) carry0 = column_max<kVecs>(s0, 0, c_count, lanes);
  if (count > 1 && s1.transform == FuseTransform::kMaxPool3x3s2) carry1 = column_max<kVecs>(s1, 0, c_count, lanes);
  if (count > 2 && s2.transform == FuseTransform::kMaxPool3x3s2) carry2 = column_max<kVecs>(s2, 0, c_count, lanes);
  uint16_t* d = dst + c0;
  for (int x = 0; x < p.out_w; ++x, d += c_count) {
    Slice<kVecs> acc = input_value<kVecs>(s0, x, c_count, lanes, carry0);
    for (int k = 0; k < kVecs; ++k) acc.v[k] = vmulq_f16(acc.v[k], w0);
    if (count > 1) {
      const Slice<kVecs> v = input_value<kVecs>(s1, x, c_count, lanes, carry1);
      for (int k = 0; k < kVecs; ++k) acc.v[k] = vfmaq_f16(acc.v[k], v.v[k], w1);
    }
    if (count > 2) {
      const Slice<kVecs> v = input_value<kVecs>(s2, x, c_count, lanes, carry2);
      for (int k = 0; k < kVecs; ++k) acc.v[k] = vfmaq_f16(acc.v[k], v.v[k], w2);
    }
    store<kVecs>(d, acc, lanes);
  }
}

}  // namespace

void weighted_sum_f16_neon(const WeightedSumF16Params& p, uint16_t* out, int row_begin, int row_end) {
  using namespace internal;
  const FusePlan plan = make_fuse_plan(p);
  const size_t c_count = plan.c_count;
  const size_t row_size = static_cast<size_t>(p.out_w) * c_count;
  for (int y = row_begin; y < row_end; ++y) {
    const FuseRowOf<uint16_t> row = make_fuse_row(p, plan, y);
    uint16_t* dst = out + static_cast<size_t>(y) * row_size;
    size_t c0 = 0;
    for (; c0 + 32 <= c_count; c0 += 32) fuse_slice<4>(p, plan, row, dst, c0, 8);
    for (; c0 + 8 <= c_count; c0 += 8) fuse_slice<1>(p, plan, row, dst, c0, 8);
    if (c0 < c_count) fuse_slice<1>(p, plan, row, dst, c0, c_count - c0);
    if (p.activation == Activation::kSwish) map_f16_neon<swish_f16x8>(dst, dst, row_size);
  }
}

}  // namespace egp::kernels

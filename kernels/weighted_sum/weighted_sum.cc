// The fused BiFPN node, written once over the SIMD vocabulary. Per output row, the channels are
// walked in slices: a wide pack (four vectors, sixteen floats in the scalar build) at a time,
// then one vector, then a partial one; inside a slice, the
// output pixels go left to right with every running value in registers. The 3x3 s2 pool reuses
// work between neighbouring pixels: the column max of a window's last column is the next
// window's first column, so each output vector loads 6 input vectors, not 9. Where max() may drop
// a NaN (x86), the pool tracks NaN lanes in a mask. Swish then runs over the finished row while it
// is in L1, four vectors at a time (per pixel it would be latency-bound).
#include <cstddef>

#include "kernels/internal/fuse_sources.h"
#include "kernels/simd/simd.h"
#include "kernels/weighted_sum/weighted_sum.h"

namespace egp::kernels {
namespace {

using namespace simd;
using Params = WeightedSumParamsOf<Elem>;
using InputSlice = internal::FuseInputSlice<Elem>;

template <template <class> class Pack>
struct ColumnMax {
  Pack<Vec> value;
  Pack<NanMask> nan;  // lanes where one of the cells was NaN (empty where max() propagates it)
};

template <template <class> class Pack, bool kPartial>
inline ColumnMax<Pack> column_max(const InputSlice& in, int j, size_t c_count, Tail t) {
  const size_t off = static_cast<size_t>(j) * c_count;
  const Pack<Vec> a = load_pack<Pack, kPartial>(in.rows[0] + off, t);
  const Pack<Vec> b = load_pack<Pack, kPartial>(in.rows[1] + off, t);
  const Pack<Vec> c = load_pack<Pack, kPartial>(in.rows[2] + off, t);
  const auto vmax = [](Vec x, Vec y) { return max(x, y); };
  ColumnMax<Pack> r{zip(zip(a, b, vmax), c, vmax), {}};
  if constexpr (!kMaxPropagatesNan) {
    const auto nan = [](Vec x, Vec y) { return nan_of(x, y); };
    r.nan = zip(zip(a, b, nan), zip(c, c, nan), [](NanMask x, NanMask y) { return either(x, y); });
  }
  return r;
}

// Inlined where a pack is a few registers; a call in the one-float build, whose sixteen-float pack
// spilled when it was inlined (bench/kernels, 3-input sum with a pool: +20 %).
#if defined(EGP_SIMD_ISA_SCALAR)
#define EGP_POOL_STEP_INLINE EGP_SIMD_NOINLINE
#else
#define EGP_POOL_STEP_INLINE EGP_SIMD_ALWAYS_INLINE
#endif

// The 3x3 s2 pool's value at output pixel x. `carry` is the column max of column 2x - pad_left
// (updated to the next pixel's first column).
template <template <class> class Pack, bool kPartial>
EGP_POOL_STEP_INLINE Pack<Vec> pooled_value(const InputSlice& in, int x, size_t c_count, Tail t, ColumnMax<Pack>& carry) {
  const int j1 = 2 * x - in.pad_left + 1;
  const int j2 = j1 + 1;
  const bool col_padded = (x == 0 && in.pad_left > 0) || j2 >= in.w;
  const ColumnMax<Pack> m1 = column_max<Pack, kPartial>(in, j1 < in.w ? j1 : in.w - 1, c_count, t);
  const ColumnMax<Pack> m2 = column_max<Pack, kPartial>(in, j2 < in.w ? j2 : in.w - 1, c_count, t);
  const auto vmax = [](Vec a, Vec b) { return max(a, b); };
  Pack<Vec> v = zip(zip(carry.value, m1.value, vmax), m2.value, vmax);
  // The floor second: on x86 max() keeps its second operand on NaN, and NaN is tracked anyway.
  v = zip(broadcast<Pack>(splat(col_padded ? 0.0f : in.floor)), v, vmax);
  if constexpr (!kMaxPropagatesNan) {
    const auto any = [](NanMask a, NanMask b) { return either(a, b); };
    const Pack<NanMask> nan = zip(zip(carry.nan, m1.nan, any), m2.nan, any);
    carry = m2;
    return zip(v, nan, [](Vec a, NanMask m) { return with_nan(a, m); });
  }
  carry = m2;
  return v;
}

// T(in)[y, x] for the slice; `carry` as in pooled_value, unused for the other transforms. Forced
// inline: the one-float build otherwise called it per pixel (bench/kernels: +5 % on the 2-input
// sum with an upsample).
template <template <class> class Pack, bool kPartial>
EGP_SIMD_ALWAYS_INLINE Pack<Vec> input_value(const InputSlice& in, int x, size_t c_count, Tail t,
                                             ColumnMax<Pack>& carry) {
  switch (in.transform) {
    case FuseTransform::kIdentity:
      return load_pack<Pack, kPartial>(in.base + static_cast<size_t>(x) * c_count, t);
    case FuseTransform::kUpsample2x:
      return load_pack<Pack, kPartial>(in.base + static_cast<size_t>(x / 2) * c_count, t);
    case FuseTransform::kMaxPool3x3s2:
      break;
  }
  return pooled_value<Pack, kPartial>(in, x, c_count, t, carry);
}

// Output row `dst`, channels [c0, c0 + the pack's width) (the partial vector for kPartial),
// before the activation.
template <template <class> class Pack, bool kPartial = false>
void fuse_slice(const Params& p, const internal::FusePlan& plan, const internal::FuseRowOf<Elem>& row, Elem* dst,
                size_t c0, Tail t = tail(0)) {
  const size_t c_count = plan.c_count;
  const int count = plan.count;
  const InputSlice s0 = internal::make_fuse_input_slice(p, plan, row, 0, c0);
  const InputSlice s1 = count > 1 ? internal::make_fuse_input_slice(p, plan, row, 1, c0) : s0;
  const InputSlice s2 = count > 2 ? internal::make_fuse_input_slice(p, plan, row, 2, c0) : s0;
  const Vec w0 = splat(plan.weight[0]);
  const Vec w1 = splat(count > 1 ? plan.weight[1] : 0.0f);
  const Vec w2 = splat(count > 2 ? plan.weight[2] : 0.0f);
  // The pool's column max of column max(-pad_left, 0) (= the first window's first in-range column).
  ColumnMax<Pack> carry0{}, carry1{}, carry2{};
  if (s0.transform == FuseTransform::kMaxPool3x3s2) carry0 = column_max<Pack, kPartial>(s0, 0, c_count, t);
  if (count > 1 && s1.transform == FuseTransform::kMaxPool3x3s2) carry1 = column_max<Pack, kPartial>(s1, 0, c_count, t);
  if (count > 2 && s2.transform == FuseTransform::kMaxPool3x3s2) carry2 = column_max<Pack, kPartial>(s2, 0, c_count, t);
  const auto plus_times = [](Vec w) { return [w](Vec v, Vec acc) { return fma(w, v, acc); }; };
  Elem* d = dst + c0;
  for (int x = 0; x < p.out_w; ++x, d += c_count) {
    Pack<Vec> acc = zip(broadcast<Pack>(w0), input_value<Pack, kPartial>(s0, x, c_count, t, carry0),
                        [](Vec w, Vec v) { return mul(w, v); });
    if (count > 1) acc = zip(input_value<Pack, kPartial>(s1, x, c_count, t, carry1), acc, plus_times(w1));
    if (count > 2) acc = zip(input_value<Pack, kPartial>(s2, x, c_count, t, carry2), acc, plus_times(w2));
    store_pack<kPartial>(d, acc, t);
  }
}

}  // namespace

void EGP_KERNEL(weighted_sum)(const Params& p, Elem* out, int row_begin, int row_end) {
  using namespace internal;
  const FusePlan plan = make_fuse_plan(p);
  const size_t c_count = plan.c_count;
  const size_t row_size = static_cast<size_t>(p.out_w) * c_count;
  for (int y = row_begin; y < row_end; ++y) {
    const FuseRowOf<Elem> row = make_fuse_row(p, plan, y);
    Elem* dst = out + static_cast<size_t>(y) * row_size;
    size_t c0 = 0;
    for (; c0 + kPackWidth<WidePack> <= c_count; c0 += kPackWidth<WidePack>) fuse_slice<WidePack>(p, plan, row, dst, c0);
    for (; c0 + kWidth <= c_count; c0 += kWidth) fuse_slice<One>(p, plan, row, dst, c0);
    if (c0 < c_count) fuse_slice<One, true>(p, plan, row, dst, c0, tail(c_count - c0));
    if (p.activation == Activation::kSwish) map<swish>(dst, dst, row_size);
  }
}

}  // namespace egp::kernels

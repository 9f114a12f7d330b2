// AVX-512 twin. Per output row, the channels are walked in slices: 64 floats (four vectors) at a
// time, then 16, then a masked rest; inside a slice, the output pixels go left to right. Every
// running value stays in a register (named struct fields: GCC keeps a runtime-indexed array of
// vectors on the stack), and the 3x3 s2 pool reuses work between neighbouring pixels: the column
// max of a window's last column is the next window's first column, so each output vector loads 6
// input vectors, not 9. Swish then runs over the finished row while it is in L1, four vectors at
// a time (per pixel it would be latency-bound).
#include <cstddef>

#include "kernels/internal/fuse_sources.h"
#include "kernels/internal/math_avx512.h"
#include "kernels/weighted_sum/weighted_sum.h"

namespace egp::kernels {
namespace {

// A slice of one vector (16 lanes, maybe masked) or four full vectors, with the same operations.
struct V1 {
  __m512 a;
};
struct M1 {
  __mmask16 a;
};
struct V4 {
  __m512 a, b, c, d;
};
struct M4 {
  __mmask16 a, b, c, d;
};

inline V1 load(const float* p, __mmask16 lanes, V1) { return {_mm512_maskz_loadu_ps(lanes, p)}; }
inline V4 load(const float* p, __mmask16, V4) {
  return {_mm512_loadu_ps(p), _mm512_loadu_ps(p + 16), _mm512_loadu_ps(p + 32), _mm512_loadu_ps(p + 48)};
}
inline void store(float* p, V1 v, __mmask16 lanes) { _mm512_mask_storeu_ps(p, lanes, v.a); }
inline void store(float* p, V4 v, __mmask16) {
  _mm512_storeu_ps(p, v.a);
  _mm512_storeu_ps(p + 16, v.b);
  _mm512_storeu_ps(p + 32, v.c);
  _mm512_storeu_ps(p + 48, v.d);
}
inline V1 vmax(V1 x, V1 y) { return {_mm512_max_ps(x.a, y.a)}; }
inline V4 vmax(V4 x, V4 y) {
  return {_mm512_max_ps(x.a, y.a), _mm512_max_ps(x.b, y.b), _mm512_max_ps(x.c, y.c), _mm512_max_ps(x.d, y.d)};
}
inline V1 vmax(V1 x, __m512 s) { return {_mm512_max_ps(x.a, s)}; }
inline V4 vmax(V4 x, __m512 s) {
  return {_mm512_max_ps(x.a, s), _mm512_max_ps(x.b, s), _mm512_max_ps(x.c, s), _mm512_max_ps(x.d, s)};
}
// Lanes where x or y is NaN.
inline M1 unordered(V1 x, V1 y) { return {_mm512_cmp_ps_mask(x.a, y.a, _CMP_UNORD_Q)}; }
inline M4 unordered(V4 x, V4 y) {
  return {_mm512_cmp_ps_mask(x.a, y.a, _CMP_UNORD_Q), _mm512_cmp_ps_mask(x.b, y.b, _CMP_UNORD_Q),
          _mm512_cmp_ps_mask(x.c, y.c, _CMP_UNORD_Q), _mm512_cmp_ps_mask(x.d, y.d, _CMP_UNORD_Q)};
}
inline M1 mor(M1 x, M1 y) { return {_kor_mask16(x.a, y.a)}; }
inline M4 mor(M4 x, M4 y) {
  return {_kor_mask16(x.a, y.a), _kor_mask16(x.b, y.b), _kor_mask16(x.c, y.c), _kor_mask16(x.d, y.d)};
}
inline V1 set_nan(V1 v, M1 m) { return {_mm512_mask_mov_ps(v.a, m.a, _mm512_set1_ps(internal::kQuietNan))}; }
inline V4 set_nan(V4 v, M4 m) {
  const __m512 nan = _mm512_set1_ps(internal::kQuietNan);
  return {_mm512_mask_mov_ps(v.a, m.a, nan), _mm512_mask_mov_ps(v.b, m.b, nan), _mm512_mask_mov_ps(v.c, m.c, nan),
          _mm512_mask_mov_ps(v.d, m.d, nan)};
}
inline V1 mul(__m512 w, V1 v) { return {_mm512_mul_ps(w, v.a)}; }
inline V4 mul(__m512 w, V4 v) {
  return {_mm512_mul_ps(w, v.a), _mm512_mul_ps(w, v.b), _mm512_mul_ps(w, v.c), _mm512_mul_ps(w, v.d)};
}
inline V1 fma(__m512 w, V1 v, V1 acc) { return {_mm512_fmadd_ps(w, v.a, acc.a)}; }
inline V4 fma(__m512 w, V4 v, V4 acc) {
  return {_mm512_fmadd_ps(w, v.a, acc.a), _mm512_fmadd_ps(w, v.b, acc.b), _mm512_fmadd_ps(w, v.c, acc.c),
          _mm512_fmadd_ps(w, v.d, acc.d)};
}

// One input, set up for one output row and one channel slice.
using InputSlice = internal::FuseInputSlice<float>;

template <class V, class M>
struct ColumnMax {
  V value;
  M nan;  // lanes where one of the cells was NaN (vmaxps drops a NaN in its first operand)
};

template <class V, class M>
inline ColumnMax<V, M> column_max(const InputSlice& in, int j, size_t c_count, __mmask16 lanes) {
  const size_t off = static_cast<size_t>(j) * c_count;
  const V a = load(in.rows[0] + off, lanes, V{});
  const V b = load(in.rows[1] + off, lanes, V{});
  const V c = load(in.rows[2] + off, lanes, V{});
  return {vmax(vmax(a, b), c), mor(unordered(a, b), unordered(c, c))};
}

// T(in)[y, x] for the slice. `carry` is the pool's column max of column 2x - pad_left (updated to
// the next pixel's first column); unused for the other transforms.
template <class V, class M>
inline V input_value(const InputSlice& in, int x, size_t c_count, __mmask16 lanes, ColumnMax<V, M>& carry) {
  switch (in.transform) {
    case FuseTransform::kIdentity:
      return load(in.base + static_cast<size_t>(x) * c_count, lanes, V{});
    case FuseTransform::kUpsample2x:
      return load(in.base + static_cast<size_t>(x / 2) * c_count, lanes, V{});
    case FuseTransform::kMaxPool3x3s2:
      break;
  }
  const int j1 = 2 * x - in.pad_left + 1;
  const int j2 = j1 + 1;
  const bool col_padded = (x == 0 && in.pad_left > 0) || j2 >= in.w;
  const ColumnMax<V, M> m1 = column_max<V, M>(in, j1 < in.w ? j1 : in.w - 1, c_count, lanes);
  const ColumnMax<V, M> m2 = column_max<V, M>(in, j2 < in.w ? j2 : in.w - 1, c_count, lanes);
  V v = vmax(vmax(carry.value, m1.value), m2.value);
  v = vmax(v, _mm512_set1_ps(col_padded ? 0.0f : in.floor));
  const M nan = mor(mor(carry.nan, m1.nan), m2.nan);
  carry = m2;
  return set_nan(v, nan);
}

// Output row `dst`, channels [c0, c0 + width of V) (of `lanes` for V1), before the activation.
template <class V, class M>
void fuse_slice(const WeightedSumParams& p, const internal::FusePlan& plan, const internal::FuseRow& row, float* dst,
                size_t c0, __mmask16 lanes) {
  const size_t c_count = plan.c_count;
  const int count = plan.count;
  const InputSlice s0 = internal::make_fuse_input_slice(p, plan, row, 0, c0);
  const InputSlice s1 = count > 1 ? internal::make_fuse_input_slice(p, plan, row, 1, c0) : s0;
  const InputSlice s2 = count > 2 ? internal::make_fuse_input_slice(p, plan, row, 2, c0) : s0;
  const __m512 w0 = _mm512_set1_ps(plan.weight[0]);
  const __m512 w1 = _mm512_set1_ps(count > 1 ? plan.weight[1] : 0.0f);
  const __m512 w2 = _mm512_set1_ps(count > 2 ? plan.weight[2] : 0.0f);
  // The pool's column max of column max(-pad_left, 0) (= the first window's first in-range column).
  ColumnMax<V, M> carry0{}, carry1{}, carry2{};
  if (s0.transform == FuseTransform::kMaxPool3x3s2) carry0 = column_max<V, M>(s0, 0, c_count, lanes);
  if (count > 1 && s1.transform == FuseTransform::kMaxPool3x3s2) carry1 = column_max<V, M>(s1, 0, c_count, lanes);
  if (count > 2 && s2.transform == FuseTransform::kMaxPool3x3s2) carry2 = column_max<V, M>(s2, 0, c_count, lanes);
  float* d = dst + c0;
  for (int x = 0; x < p.out_w; ++x, d += c_count) {
    V acc = mul(w0, input_value<V, M>(s0, x, c_count, lanes, carry0));
    if (count > 1) acc = fma(w1, input_value<V, M>(s1, x, c_count, lanes, carry1), acc);
    if (count > 2) acc = fma(w2, input_value<V, M>(s2, x, c_count, lanes, carry2), acc);
    store(d, acc, lanes);
  }
}

}  // namespace

void weighted_sum_avx512(const WeightedSumParams& p, float* out, int row_begin, int row_end) {
  using namespace internal;
  const FusePlan plan = make_fuse_plan(p);
  const size_t c_count = plan.c_count;
  const size_t row_size = static_cast<size_t>(p.out_w) * c_count;
  for (int y = row_begin; y < row_end; ++y) {
    const FuseRow row = make_fuse_row(p, plan, y);
    float* dst = out + static_cast<size_t>(y) * row_size;
    size_t c0 = 0;
    for (; c0 + 64 <= c_count; c0 += 64) fuse_slice<V4, M4>(p, plan, row, dst, c0, 0xFFFF);
    for (; c0 + 16 <= c_count; c0 += 16) fuse_slice<V1, M1>(p, plan, row, dst, c0, 0xFFFF);
    if (c0 < c_count) fuse_slice<V1, M1>(p, plan, row, dst, c0, tail_mask_avx512(c_count - c0));
    if (p.activation == Activation::kSwish) swish_array_avx512(dst, dst, row_size);
  }
}

}  // namespace egp::kernels

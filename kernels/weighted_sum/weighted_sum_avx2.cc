// AVX2 twin: the structure of weighted_sum_avx512.cc (see there) with 8-float vectors: slices of
// 32 floats (four vectors), then 8, then a maskload/maskstore rest.
#include <cstddef>

#include "kernels/internal/fuse_sources.h"
#include "kernels/internal/math_avx2.h"
#include "kernels/weighted_sum/weighted_sum.h"

namespace egp::kernels {
namespace {

// Slices of one full vector, one masked vector (the rest), or four full vectors. M holds all-ones
// lanes where a value was NaN.
struct V1 {
  __m256 a;
};
struct V1Tail {
  __m256 a;
};
struct V4 {
  __m256 a, b, c, d;
};

inline V1 load(const float* p, __m256i, V1) { return {_mm256_loadu_ps(p)}; }
inline V1Tail load(const float* p, __m256i lanes, V1Tail) { return {_mm256_maskload_ps(p, lanes)}; }
inline V4 load(const float* p, __m256i, V4) {
  return {_mm256_loadu_ps(p), _mm256_loadu_ps(p + 8), _mm256_loadu_ps(p + 16), _mm256_loadu_ps(p + 24)};
}
inline void store(float* p, V1 v, __m256i) { _mm256_storeu_ps(p, v.a); }
inline void store(float* p, V1Tail v, __m256i lanes) { _mm256_maskstore_ps(p, lanes, v.a); }
inline void store(float* p, V4 v, __m256i) {
  _mm256_storeu_ps(p, v.a);
  _mm256_storeu_ps(p + 8, v.b);
  _mm256_storeu_ps(p + 16, v.c);
  _mm256_storeu_ps(p + 24, v.d);
}

// The element-wise operations, the same for every slice type.
template <class V, class F>
inline V map2(V x, V y, F f) {
  if constexpr (sizeof(V) == sizeof(V4)) {
    return {f(x.a, y.a), f(x.b, y.b), f(x.c, y.c), f(x.d, y.d)};
  } else {
    return {f(x.a, y.a)};
  }
}
template <class V>
inline V vmax(V x, V y) {
  return map2(x, y, [](__m256 a, __m256 b) { return _mm256_max_ps(a, b); });
}
template <class V>
inline V unordered(V x, V y) {
  return map2(x, y, [](__m256 a, __m256 b) { return _mm256_cmp_ps(a, b, _CMP_UNORD_Q); });
}
template <class V>
inline V vor(V x, V y) {
  return map2(x, y, [](__m256 a, __m256 b) { return _mm256_or_ps(a, b); });
}
template <class V>
inline V broadcast(__m256 s) {
  if constexpr (sizeof(V) == sizeof(V4)) {
    return {s, s, s, s};
  } else {
    return {s};
  }
}
template <class V>
inline V set_nan(V v, V m) {
  return map2(v, m, [](__m256 a, __m256 b) { return _mm256_blendv_ps(a, _mm256_set1_ps(internal::kQuietNan), b); });
}
template <class V>
inline V fma(__m256 w, V v, V acc) {
  return map2(v, acc, [w](__m256 a, __m256 b) { return _mm256_fmadd_ps(w, a, b); });
}

using InputSlice = internal::FuseInputSlice<float>;

template <class V>
struct ColumnMax {
  V value;
  V nan;
};

template <class V>
inline ColumnMax<V> column_max(const InputSlice& in, int j, size_t c_count, __m256i lanes) {
  const size_t off = static_cast<size_t>(j) * c_count;
  const V a = load(in.rows[0] + off, lanes, V{});
  const V b = load(in.rows[1] + off, lanes, V{});
  const V c = load(in.rows[2] + off, lanes, V{});
  return {vmax(vmax(a, b), c), vor(unordered(a, b), unordered(c, c))};
}

template <class V>
inline V input_value(const InputSlice& in, int x, size_t c_count, __m256i lanes, ColumnMax<V>& carry) {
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
  const ColumnMax<V> m1 = column_max<V>(in, j1 < in.w ? j1 : in.w - 1, c_count, lanes);
  const ColumnMax<V> m2 = column_max<V>(in, j2 < in.w ? j2 : in.w - 1, c_count, lanes);
  V v = vmax(vmax(carry.value, m1.value), m2.value);
  v = vmax(v, broadcast<V>(_mm256_set1_ps(col_padded ? 0.0f : in.floor)));
  const V nan = vor(vor(carry.nan, m1.nan), m2.nan);
  carry = m2;
  return set_nan(v, nan);
}

template <class V>
void fuse_slice(const WeightedSumParams& p, const internal::FusePlan& plan, const internal::FuseRow& row, float* dst,
                size_t c0, __m256i lanes) {
  const size_t c_count = plan.c_count;
  const int count = plan.count;
  const InputSlice s0 = internal::make_fuse_input_slice(p, plan, row, 0, c0);
  const InputSlice s1 = count > 1 ? internal::make_fuse_input_slice(p, plan, row, 1, c0) : s0;
  const InputSlice s2 = count > 2 ? internal::make_fuse_input_slice(p, plan, row, 2, c0) : s0;
  const __m256 w0 = _mm256_set1_ps(plan.weight[0]);
  const __m256 w1 = _mm256_set1_ps(count > 1 ? plan.weight[1] : 0.0f);
  const __m256 w2 = _mm256_set1_ps(count > 2 ? plan.weight[2] : 0.0f);
  ColumnMax<V> carry0{}, carry1{}, carry2{};
  if (s0.transform == FuseTransform::kMaxPool3x3s2) carry0 = column_max<V>(s0, 0, c_count, lanes);
  if (count > 1 && s1.transform == FuseTransform::kMaxPool3x3s2) carry1 = column_max<V>(s1, 0, c_count, lanes);
  if (count > 2 && s2.transform == FuseTransform::kMaxPool3x3s2) carry2 = column_max<V>(s2, 0, c_count, lanes);
  float* d = dst + c0;
  for (int x = 0; x < p.out_w; ++x, d += c_count) {
    V acc = fma(w0, input_value<V>(s0, x, c_count, lanes, carry0), broadcast<V>(_mm256_setzero_ps()));
    if (count > 1) acc = fma(w1, input_value<V>(s1, x, c_count, lanes, carry1), acc);
    if (count > 2) acc = fma(w2, input_value<V>(s2, x, c_count, lanes, carry2), acc);
    store(d, acc, lanes);
  }
}

}  // namespace

void weighted_sum_avx2(const WeightedSumParams& p, float* out, int row_begin, int row_end) {
  using namespace internal;
  const FusePlan plan = make_fuse_plan(p);
  const size_t c_count = plan.c_count;
  const size_t row_size = static_cast<size_t>(p.out_w) * c_count;
  const __m256i all = _mm256_set1_epi32(-1);
  for (int y = row_begin; y < row_end; ++y) {
    const FuseRow row = make_fuse_row(p, plan, y);
    float* dst = out + static_cast<size_t>(y) * row_size;
    size_t c0 = 0;
    for (; c0 + 32 <= c_count; c0 += 32) fuse_slice<V4>(p, plan, row, dst, c0, all);
    for (; c0 + 8 <= c_count; c0 += 8) fuse_slice<V1>(p, plan, row, dst, c0, all);
    if (c0 < c_count) fuse_slice<V1Tail>(p, plan, row, dst, c0, tail_mask_avx2(c_count - c0));
    if (p.activation == Activation::kSwish) swish_array_avx2(dst, dst, row_size);
  }
}

}  // namespace egp::kernels

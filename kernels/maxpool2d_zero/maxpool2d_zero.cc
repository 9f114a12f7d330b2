// Zero-padded max-pool, written once over the SIMD vocabulary. The BiFPN's 3x3 s2 SAME pool runs
// as a one-input weighted sum (exact, and it reuses column maxima between windows); any other
// shape goes per output pixel, a vector of channels at a time (the last one partial),
// max-reducing the window's in-range cells in a register. Where max() may drop a NaN (x86) it is
// tracked in a mask, one compare per pair of cells. The one-float build instead walks the
// channels innermost for every shape, so the compiler vectorises over them (bench/kernels: the
// 3x3 s2 pool took 1.4 x as long through the weighted sum, whose packs it cannot vectorise).
#include <cstddef>

#include "kernels/internal/window.h"
#include "kernels/maxpool2d_zero/maxpool2d_zero.h"
#include "kernels/simd/simd.h"
#include "kernels/weighted_sum/weighted_sum.h"

namespace egp::kernels {

void EGP_KERNEL(weighted_sum)(const WeightedSumParamsOf<simd::Elem>& params, simd::Elem* out, int row_begin,
                              int row_end);

namespace {

using namespace simd;

// f(win, rows, cols, init, dst) for each output pixel of rows [row_begin, row_end): the window's
// first in-range cell, its in-range rows and columns (no rows when it lies wholly in the padding,
// pad >= kernel) and the value the max starts from (0 when the window reaches into the zero
// padding, else -inf).
template <class F>
void for_each_window(const MaxPoolParams& p, const Elem* in, Elem* out, int row_begin, int row_end, F f) {
  using namespace internal;
  const size_t c_count = static_cast<size_t>(p.channels);
  const size_t row_stride = static_cast<size_t>(p.in_w) * c_count;
  for (int y = row_begin; y < row_end; ++y) {
    const WindowSpan wy = clip_window(y * p.stride_h - p.pad_top, p.kernel_h, p.in_h);
    Elem* dst = out + static_cast<size_t>(y) * static_cast<size_t>(p.out_w) * c_count;
    for (int x = 0; x < p.out_w; ++x, dst += c_count) {
      const WindowSpan wx = clip_window(x * p.stride_w - p.pad_left, p.kernel_w, p.in_w);
      const Vec init = wy.padded || wx.padded ? zero() : splat(-kPosInf);
      const int rows = wx.count == 0 ? 0 : wy.count;
      const Elem* win =
          rows == 0 ? in : in + static_cast<size_t>(wy.begin) * row_stride + static_cast<size_t>(wx.begin) * c_count;
      f(win, rows, wx.count, init, dst);
    }
  }
}

template <bool kPartial>
inline void pool_slice(const Elem* win, int rows, int cols, size_t row_stride, size_t c_count, Vec init, Elem* dst,
                       Tail t) {
  Vec m = init;
  NanMask nan = no_nan();
  for (int r = 0; r < rows; ++r) {
    const Elem* cell = win + static_cast<size_t>(r) * row_stride;
    int k = 0;
    for (; k + 2 <= cols; k += 2, cell += 2 * c_count) {
      const Vec a = load_pack<One, kPartial>(cell, t).a;
      const Vec b = load_pack<One, kPartial>(cell + c_count, t).a;
      m = max(max(m, a), b);
      if constexpr (!kMaxPropagatesNan) nan = either(nan, nan_of(a, b));
    }
    if (k < cols) {
      const Vec a = load_pack<One, kPartial>(cell, t).a;
      m = max(m, a);
      if constexpr (!kMaxPropagatesNan) nan = either(nan, nan_of(a, a));
    }
  }
  store_pack<kPartial>(dst, One<Vec>{with_nan(m, nan)}, t);
}

// The one-float build's loop (a template so that only that build instantiates it: it stores a
// Vec into an Elem).
template <class V>
void pool_channels_inner(const MaxPoolParams& p, const Elem* in, Elem* out, int row_begin, int row_end) {
  static_assert(sizeof(V) == sizeof(Elem), "one element per vector");
  const size_t c_count = static_cast<size_t>(p.channels);
  const size_t row_stride = static_cast<size_t>(p.in_w) * c_count;
  for_each_window(p, in, out, row_begin, row_end, [&](const Elem* win, int rows, int cols, V init, Elem* dst) {
    for (size_t c = 0; c < c_count; ++c) dst[c] = init;
    for (int r = 0; r < rows; ++r) {
      for (int k = 0; k < cols; ++k) {
        const Elem* cell = win + static_cast<size_t>(r) * row_stride + static_cast<size_t>(k) * c_count;
        for (size_t c = 0; c < c_count; ++c) dst[c] = max(V{dst[c]}, V{cell[c]});
      }
    }
  });
}

}  // namespace

void EGP_KERNEL(maxpool2d_zero)(const MaxPoolParams& p, const Elem* in, Elem* out, int row_begin, int row_end) {
  if constexpr (kWidth == 1) {
    pool_channels_inner<Vec>(p, in, out, row_begin, row_end);
    return;
  }
  if (maxpool_is_same_3x3s2(p)) {
    EGP_KERNEL(weighted_sum)(maxpool_as_weighted_sum(p, in), out, row_begin, row_end);
    return;
  }
  const size_t c_count = static_cast<size_t>(p.channels);
  const size_t row_stride = static_cast<size_t>(p.in_w) * c_count;
  const size_t c_main = c_count - c_count % kWidth;
  const Tail rest = tail(c_count - c_main);
  for_each_window(p, in, out, row_begin, row_end, [&](const Elem* win, int rows, int cols, Vec init, Elem* dst) {
    for (size_t c = 0; c < c_main; c += kWidth) {
      pool_slice<false>(win + c, rows, cols, row_stride, c_count, init, dst + c, rest);
    }
    if (c_main < c_count) pool_slice<true>(win + c_main, rows, cols, row_stride, c_count, init, dst + c_main, rest);
  });
}

}  // namespace egp::kernels

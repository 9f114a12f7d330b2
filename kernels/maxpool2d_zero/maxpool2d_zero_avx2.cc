// AVX2 twin: per output pixel, one 8-float channel slice at a time (the last one masked), the
// window's in-range cells are max-reduced in a register. vmaxps drops a NaN in its first operand,
// so NaN is tracked in a mask, one unordered compare per pair of cells.
#include <cstddef>

#include "kernels/internal/math_avx2.h"
#include "kernels/internal/window.h"
#include "kernels/maxpool2d_zero/maxpool2d_zero.h"
#include "kernels/weighted_sum/weighted_sum.h"

namespace egp::kernels {
namespace {

template <bool kMasked>
inline __m256 load(const float* p, __m256i lanes) {
  if (kMasked) return _mm256_maskload_ps(p, lanes);
  return _mm256_loadu_ps(p);
}

template <bool kMasked>
inline void pool_slice(const float* win, int rows, int cols, size_t row_stride, size_t c_count, __m256 init,
                       float* dst, __m256i lanes) {
  __m256 m = init;
  __m256 nan = _mm256_setzero_ps();
  for (int r = 0; r < rows; ++r) {
    const float* cell = win + static_cast<size_t>(r) * row_stride;
    int k = 0;
    for (; k + 2 <= cols; k += 2, cell += 2 * c_count) {
      const __m256 a = load<kMasked>(cell, lanes);
      const __m256 b = load<kMasked>(cell + c_count, lanes);
      m = _mm256_max_ps(_mm256_max_ps(m, a), b);
      nan = _mm256_or_ps(nan, _mm256_cmp_ps(a, b, _CMP_UNORD_Q));
    }
    if (k < cols) {
      const __m256 a = load<kMasked>(cell, lanes);
      m = _mm256_max_ps(m, a);
      nan = _mm256_or_ps(nan, _mm256_cmp_ps(a, a, _CMP_UNORD_Q));
    }
  }
  const __m256 r = _mm256_blendv_ps(m, _mm256_set1_ps(internal::kQuietNan), nan);
  if (kMasked) {
    _mm256_maskstore_ps(dst, lanes, r);
  } else {
    _mm256_storeu_ps(dst, r);
  }
}

}  // namespace

void maxpool2d_zero_avx2(const MaxPoolParams& p, const float* in, float* out, int row_begin, int row_end) {
  if (maxpool_is_same_3x3s2(p)) {
    weighted_sum_avx2(maxpool_as_weighted_sum(p, in), out, row_begin, row_end);
    return;
  }
  using namespace internal;
  const size_t c_count = static_cast<size_t>(p.channels);
  const size_t row_stride = static_cast<size_t>(p.in_w) * c_count;
  const __m256i all = _mm256_set1_epi32(-1);
  const __m256i tail = tail_mask_avx2(c_count % 8);
  for (int y = row_begin; y < row_end; ++y) {
    const WindowSpan wy = clip_window(y * p.stride_h - p.pad_top, p.kernel_h, p.in_h);
    float* dst = out + static_cast<size_t>(y) * static_cast<size_t>(p.out_w) * c_count;
    for (int x = 0; x < p.out_w; ++x, dst += c_count) {
      const WindowSpan wx = clip_window(x * p.stride_w - p.pad_left, p.kernel_w, p.in_w);
      // Padded cells are zeros; a window entirely in the padding (pad >= kernel) reads nothing.
      const __m256 init = wy.padded || wx.padded ? _mm256_setzero_ps() : _mm256_set1_ps(-kPosInf);
      const int rows = wx.count == 0 ? 0 : wy.count;
      const float* win =
          rows == 0 ? in : in + static_cast<size_t>(wy.begin) * row_stride + static_cast<size_t>(wx.begin) * c_count;
      size_t c = 0;
      for (; c + 8 <= c_count; c += 8) {
        pool_slice<false>(win + c, rows, wx.count, row_stride, c_count, init, dst + c, all);
      }
      if (c < c_count) pool_slice<true>(win + c, rows, wx.count, row_stride, c_count, init, dst + c, tail);
    }
  }
}

}  // namespace egp::kernels

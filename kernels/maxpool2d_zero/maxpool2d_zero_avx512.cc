// AVX-512 twin: per output pixel, one 16-float channel slice at a time (the last one masked), the
// window's in-range cells are max-reduced in a register. vmaxps drops a NaN in its first operand,
// so NaN is tracked in a mask, one unordered compare per pair of cells.
#include <cstddef>

#include "kernels/internal/math_avx512.h"
#include "kernels/internal/window.h"
#include "kernels/maxpool2d_zero/maxpool2d_zero.h"
#include "kernels/weighted_sum/weighted_sum.h"

namespace egp::kernels {
namespace {

inline void pool_slice(const float* win, int rows, int cols, size_t row_stride, size_t c_count, __m512 init,
                       float* dst, __mmask16 lanes) {
  __m512 m = init;
  __mmask16 nan = 0;
  for (int r = 0; r < rows; ++r) {
    const float* cell = win + static_cast<size_t>(r) * row_stride;
    int k = 0;
    for (; k + 2 <= cols; k += 2, cell += 2 * c_count) {
      const __m512 a = _mm512_maskz_loadu_ps(lanes, cell);
      const __m512 b = _mm512_maskz_loadu_ps(lanes, cell + c_count);
      m = _mm512_max_ps(_mm512_max_ps(m, a), b);
      nan = _kor_mask16(nan, _mm512_cmp_ps_mask(a, b, _CMP_UNORD_Q));
    }
    if (k < cols) {
      const __m512 a = _mm512_maskz_loadu_ps(lanes, cell);
      m = _mm512_max_ps(m, a);
      nan = _kor_mask16(nan, _mm512_cmp_ps_mask(a, a, _CMP_UNORD_Q));
    }
  }
  _mm512_mask_storeu_ps(dst, lanes, _mm512_mask_mov_ps(m, nan, _mm512_set1_ps(internal::kQuietNan)));
}

}  // namespace

void maxpool2d_zero_avx512(const MaxPoolParams& p, const float* in, float* out, int row_begin, int row_end) {
  if (maxpool_is_same_3x3s2(p)) {
    weighted_sum_avx512(maxpool_as_weighted_sum(p, in), out, row_begin, row_end);
    return;
  }
  using namespace internal;
  const size_t c_count = static_cast<size_t>(p.channels);
  const size_t row_stride = static_cast<size_t>(p.in_w) * c_count;
  const __mmask16 tail = tail_mask_avx512(c_count % 16);
  for (int y = row_begin; y < row_end; ++y) {
    const WindowSpan wy = clip_window(y * p.stride_h - p.pad_top, p.kernel_h, p.in_h);
    float* dst = out + static_cast<size_t>(y) * static_cast<size_t>(p.out_w) * c_count;
    for (int x = 0; x < p.out_w; ++x, dst += c_count) {
      const WindowSpan wx = clip_window(x * p.stride_w - p.pad_left, p.kernel_w, p.in_w);
      // Padded cells are zeros; a window entirely in the padding (pad >= kernel) reads nothing.
      const __m512 init = wy.padded || wx.padded ? _mm512_setzero_ps() : _mm512_set1_ps(-kPosInf);
      const int rows = wx.count == 0 ? 0 : wy.count;
      const float* win =
          rows == 0 ? in : in + static_cast<size_t>(wy.begin) * row_stride + static_cast<size_t>(wx.begin) * c_count;
      size_t c = 0;
      for (; c + 16 <= c_count; c += 16) pool_slice(win + c, rows, wx.count, row_stride, c_count, init, dst + c, 0xFFFF);
      if (c < c_count) pool_slice(win + c, rows, wx.count, row_stride, c_count, init, dst + c, tail);
    }
  }
}

}  // namespace egp::kernels

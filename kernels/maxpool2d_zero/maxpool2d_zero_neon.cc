// NEON twin: per output pixel, one 4-float channel slice at a time, the window's in-range cells
// are max-reduced in a register (FMAX propagates NaN). The last 1-3 channels go one by one.
#include <cstddef>

#include "kernels/internal/math_neon.h"
#include "kernels/internal/math_scalar.h"
#include "kernels/internal/window.h"
#include "kernels/maxpool2d_zero/maxpool2d_zero.h"
#include "kernels/weighted_sum/weighted_sum.h"

namespace egp::kernels {

void maxpool2d_zero_neon(const MaxPoolParams& p, const float* in, float* out, int row_begin, int row_end) {
  if (maxpool_is_same_3x3s2(p)) {
    weighted_sum_neon(maxpool_as_weighted_sum(p, in), out, row_begin, row_end);
    return;
  }
  using namespace internal;
  const size_t c_count = static_cast<size_t>(p.channels);
  const size_t row_stride = static_cast<size_t>(p.in_w) * c_count;
  for (int y = row_begin; y < row_end; ++y) {
    const WindowSpan wy = clip_window(y * p.stride_h - p.pad_top, p.kernel_h, p.in_h);
    float* dst = out + static_cast<size_t>(y) * static_cast<size_t>(p.out_w) * c_count;
    for (int x = 0; x < p.out_w; ++x, dst += c_count) {
      const WindowSpan wx = clip_window(x * p.stride_w - p.pad_left, p.kernel_w, p.in_w);
      // Padded cells are zeros; a window entirely in the padding (pad >= kernel) reads nothing.
      const float init = wy.padded || wx.padded ? 0.0f : -kPosInf;
      const int rows = wx.count == 0 ? 0 : wy.count;
      const float* win =
          rows == 0 ? in : in + static_cast<size_t>(wy.begin) * row_stride + static_cast<size_t>(wx.begin) * c_count;
      size_t c = 0;
      for (; c + 4 <= c_count; c += 4) {
        float32x4_t m = vdupq_n_f32(init);
        for (int r = 0; r < rows; ++r) {
          const float* cell = win + static_cast<size_t>(r) * row_stride + c;
          for (int k = 0; k < wx.count; ++k, cell += c_count) m = max_nan_neon(m, vld1q_f32(cell));
        }
        vst1q_f32(dst + c, m);
      }
      for (; c < c_count; ++c) {
        float m = init;
        for (int r = 0; r < rows; ++r) {
          const float* cell = win + static_cast<size_t>(r) * row_stride + c;
          for (int k = 0; k < wx.count; ++k, cell += c_count) m = max_nan_scalar(m, *cell);
        }
        dst[c] = m;
      }
    }
  }
}

}  // namespace egp::kernels

#include <cstddef>

#include "kernels/internal/math_scalar.h"
#include "kernels/internal/window.h"
#include "kernels/maxpool2d_zero/maxpool2d_zero.h"

namespace egp::kernels {

void maxpool2d_zero_scalar(const MaxPoolParams& p, const float* in, float* out, int row_begin, int row_end) {
  using namespace internal;
  const size_t c_count = static_cast<size_t>(p.channels);
  const size_t row_stride = static_cast<size_t>(p.in_w) * c_count;
  for (int y = row_begin; y < row_end; ++y) {
    const WindowSpan wy = clip_window(y * p.stride_h - p.pad_top, p.kernel_h, p.in_h);
    float* dst = out + static_cast<size_t>(y) * static_cast<size_t>(p.out_w) * c_count;
    for (int x = 0; x < p.out_w; ++x, dst += c_count) {
      const WindowSpan wx = clip_window(x * p.stride_w - p.pad_left, p.kernel_w, p.in_w);
      const float init = wy.padded || wx.padded ? 0.0f : -kPosInf;
      for (size_t c = 0; c < c_count; ++c) dst[c] = init;
      if (wy.count == 0 || wx.count == 0) continue;
      const float* win = in + static_cast<size_t>(wy.begin) * row_stride + static_cast<size_t>(wx.begin) * c_count;
      for (int r = 0; r < wy.count; ++r) {
        for (int k = 0; k < wx.count; ++k) {
          const float* cell = win + static_cast<size_t>(r) * row_stride + static_cast<size_t>(k) * c_count;
          for (size_t c = 0; c < c_count; ++c) dst[c] = max_nan_scalar(dst[c], cell[c]);
        }
      }
    }
  }
}

}  // namespace egp::kernels

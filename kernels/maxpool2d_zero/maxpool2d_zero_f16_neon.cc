// FP16 twin: per output pixel, 8 channels at a time, the window's in-range cells max-reduced in
// a register (FMAX propagates NaN); padded cells are the zero the accumulator starts from.
#include <cstddef>

#include "kernels/internal/math_neon_f16.h"
#include "kernels/internal/window.h"
#include "kernels/maxpool2d_zero/maxpool2d_zero.h"

namespace egp::kernels {

void maxpool2d_zero_f16_neon(const MaxPoolParams& p, const uint16_t* in, uint16_t* out, int row_begin, int row_end) {
  using namespace internal;
  const size_t c_count = static_cast<size_t>(p.channels);
  const size_t row_stride = static_cast<size_t>(p.in_w) * c_count;
  const uint16_t kNegInf = 0xfc00, kZero = 0;
  for (int y = row_begin; y < row_end; ++y) {
    const WindowSpan wy = clip_window(y * p.stride_h - p.pad_top, p.kernel_h, p.in_h);
    uint16_t* dst = out + static_cast<size_t>(y) * static_cast<size_t>(p.out_w) * c_count;
    for (int x = 0; x < p.out_w; ++x, dst += c_count) {
      const WindowSpan wx = clip_window(x * p.stride_w - p.pad_left, p.kernel_w, p.in_w);
      // Padded cells are zeros; a window entirely in the padding (pad >= kernel) reads nothing.
      const float16x8_t init = vreinterpretq_f16_u16(vdupq_n_u16(wy.padded || wx.padded ? kZero : kNegInf));
      const int rows = wx.count == 0 ? 0 : wy.count;
      const uint16_t* win =
          rows == 0 ? in : in + static_cast<size_t>(wy.begin) * row_stride + static_cast<size_t>(wx.begin) * c_count;
      for (size_t c = 0; c < c_count; c += 8) {
        const size_t n = c_count - c < 8 ? c_count - c : 8;
        float16x8_t m = init;
        for (int r = 0; r < rows; ++r) {
          const uint16_t* cell = win + static_cast<size_t>(r) * row_stride + c;
          for (int k = 0; k < wx.count; ++k, cell += c_count)
            m = vmaxq_f16(m, n == 8 ? load_f16x8(cell) : load_partial_f16x8(cell, n));
        }
        if (n == 8) {
          store_f16x8(dst + c, m);
        } else {
          store_partial_f16x8(dst + c, m, n);
        }
      }
    }
  }
}

}  // namespace egp::kernels

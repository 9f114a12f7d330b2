// Reference twins: the spec. Every window cell is visited; a cell outside the input is 0.
#include <cstddef>
#include <limits>

#include "kernels/half.h"
#include "kernels/maxpool2d_zero/maxpool2d_zero.h"

namespace egp::kernels {
namespace {

template <typename Element>
void maxpool_loop(const MaxPoolParams& p, const Element* in, Element* out, int row_begin, int row_end) {
  const size_t c_count = static_cast<size_t>(p.channels);
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < p.out_w; ++x) {
      for (size_t c = 0; c < c_count; ++c) {
        float m = -std::numeric_limits<float>::infinity();
        bool nan = false;
        for (int ky = 0; ky < p.kernel_h; ++ky) {
          for (int kx = 0; kx < p.kernel_w; ++kx) {
            const int iy = y * p.stride_h - p.pad_top + ky;
            const int ix = x * p.stride_w - p.pad_left + kx;
            float v = 0.0f;
            if (iy >= 0 && iy < p.in_h && ix >= 0 && ix < p.in_w) {
              v = to_float(in[(static_cast<size_t>(iy) * static_cast<size_t>(p.in_w) + static_cast<size_t>(ix)) * c_count + c]);
            }
            if (v != v) nan = true;
            if (v > m) m = v;
          }
        }
        out[(static_cast<size_t>(y) * static_cast<size_t>(p.out_w) + static_cast<size_t>(x)) * c_count + c] =
            from_float<Element>(nan ? std::numeric_limits<float>::quiet_NaN() : m);
      }
    }
  }
}

}  // namespace

void maxpool2d_zero_ref(const MaxPoolParams& p, const float* in, float* out, int row_begin, int row_end) {
  maxpool_loop(p, in, out, row_begin, row_end);
}

void maxpool2d_zero_ref_f16(const MaxPoolParams& p, const uint16_t* in, uint16_t* out, int row_begin, int row_end) {
  maxpool_loop(p, in, out, row_begin, row_end);
}

}  // namespace egp::kernels

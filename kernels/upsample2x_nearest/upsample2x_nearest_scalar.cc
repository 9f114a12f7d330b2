#include <cstddef>
#include <cstring>

#include "kernels/upsample2x_nearest/upsample2x_nearest.h"

namespace egp::kernels {

void upsample2x_nearest_scalar(const Upsample2xParams& params, const float* in, float* out, int row_begin,
                               int row_end) {
  const size_t c_count = static_cast<size_t>(params.channels);
  const size_t out_row = static_cast<size_t>(params.out_w) * c_count;
  const size_t in_row = static_cast<size_t>(params.in_w) * c_count;
  for (int y = row_begin; y < row_end; ++y) {
    float* dst = out + static_cast<size_t>(y) * out_row;
    if ((y & 1) != 0 && y > row_begin) {
      std::memcpy(dst, dst - out_row, out_row * sizeof(float));  // same source row as the one just written
      continue;
    }
    const float* src = in + static_cast<size_t>(y / 2) * in_row;
    for (int x = 0; x < params.out_w; ++x) {
      const float* s = src + static_cast<size_t>(x / 2) * c_count;
      float* d = dst + static_cast<size_t>(x) * c_count;
      for (size_t c = 0; c < c_count; ++c) d[c] = s[c];
    }
  }
}

}  // namespace egp::kernels

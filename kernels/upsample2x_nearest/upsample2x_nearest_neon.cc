#include <cstring>

#include "kernels/internal/math_neon.h"
#include "kernels/upsample2x_nearest/upsample2x_nearest.h"

namespace egp::kernels {

void upsample2x_nearest_neon(const Upsample2xParams& params, const float* in, float* out, int row_begin,
                             int row_end) {
  const size_t c_count = static_cast<size_t>(params.channels);
  const size_t c_main = c_count & ~static_cast<size_t>(3);
  const size_t out_row = static_cast<size_t>(params.out_w) * c_count;
  const size_t in_row = static_cast<size_t>(params.in_w) * c_count;
  for (int y = row_begin; y < row_end; ++y) {
    float* dst = out + static_cast<size_t>(y) * out_row;
    if ((y & 1) != 0 && y > row_begin) {
      std::memcpy(dst, dst - out_row, out_row * sizeof(float));  // same source row as the one just written
      continue;
    }
    const float* src = in + static_cast<size_t>(y / 2) * in_row;
    for (int x = 0; x < params.out_w; x += 2) {
      // One load, stored to output pixels x and x + 1 (if x + 1 exists).
      const float* s = src + static_cast<size_t>(x / 2) * c_count;
      float* d0 = dst + static_cast<size_t>(x) * c_count;
      float* d1 = d0 + c_count;
      const bool pair = x + 1 < params.out_w;
      size_t c = 0;
      for (; c < c_main; c += 4) {
        const float32x4_t v = vld1q_f32(s + c);
        vst1q_f32(d0 + c, v);
        if (pair) vst1q_f32(d1 + c, v);
      }
      for (; c < c_count; ++c) {
        d0[c] = s[c];
        if (pair) d1[c] = s[c];
      }
    }
  }
}

}  // namespace egp::kernels

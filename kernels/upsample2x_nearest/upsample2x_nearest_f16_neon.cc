// FP16 twin: each input pixel's channels copied to its two output columns, 8 halves per vector.
#include <cstring>

#include "kernels/internal/math_neon_f16.h"
#include "kernels/upsample2x_nearest/upsample2x_nearest.h"

namespace egp::kernels {

void upsample2x_nearest_f16_neon(const Upsample2xParams& p, const uint16_t* in, uint16_t* out, int row_begin,
                                 int row_end) {
  const size_t c_count = static_cast<size_t>(p.channels);
  for (int y = row_begin; y < row_end; ++y) {
    const uint16_t* src_row = in + static_cast<size_t>(y / 2) * static_cast<size_t>(p.in_w) * c_count;
    uint16_t* dst = out + static_cast<size_t>(y) * static_cast<size_t>(p.out_w) * c_count;
    for (int x = 0; x < p.out_w; ++x, dst += c_count) {
      const uint16_t* src = src_row + static_cast<size_t>(x / 2) * c_count;
      size_t c = 0;
      for (; c + 8 <= c_count; c += 8) vst1q_u16(dst + c, vld1q_u16(src + c));
      if (c < c_count) std::memcpy(dst + c, src + c, (c_count - c) * sizeof(uint16_t));
    }
  }
}

}  // namespace egp::kernels

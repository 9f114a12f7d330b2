// Nearest 2x upsample, written once over the SIMD vocabulary: each input pixel's channels are
// loaded once and stored to its two output columns; an odd output row repeats the row above it
// (same source row), so it is one memcpy.
#include <cstring>

#include "kernels/simd/simd.h"
#include "kernels/upsample2x_nearest/upsample2x_nearest.h"

namespace egp::kernels {

void EGP_KERNEL(upsample2x_nearest)(const Upsample2xParams& params, const simd::Elem* in, simd::Elem* out,
                                    int row_begin, int row_end) {
  using namespace simd;
  const size_t c_count = static_cast<size_t>(params.channels);
  const size_t c_main = c_count - c_count % kWidth;
  const Tail rest = tail(c_count - c_main);
  const size_t out_row = static_cast<size_t>(params.out_w) * c_count;
  const size_t in_row = static_cast<size_t>(params.in_w) * c_count;
  for (int y = row_begin; y < row_end; ++y) {
    Elem* dst = out + static_cast<size_t>(y) * out_row;
    if ((y & 1) != 0 && y > row_begin) {
      std::memcpy(dst, dst - out_row, out_row * sizeof(Elem));
      continue;
    }
    const Elem* src = in + static_cast<size_t>(y / 2) * in_row;
    for (int x = 0; x < params.out_w; x += 2) {
      const Elem* s = src + static_cast<size_t>(x / 2) * c_count;
      Elem* d0 = dst + static_cast<size_t>(x) * c_count;
      Elem* d1 = d0 + c_count;
      const bool pair = x + 1 < params.out_w;
      for (size_t c = 0; c < c_main; c += kWidth) {
        const Vec v = load(s + c);
        store(d0 + c, v);
        if (pair) store(d1 + c, v);
      }
      if (c_main < c_count) {
        const Vec v = load(s + c_main, rest);
        store(d0 + c_main, v, rest);
        if (pair) store(d1 + c_main, v, rest);
      }
    }
  }
}

}  // namespace egp::kernels

#include <cstring>

#include "kernels/internal/math_avx2.h"
#include "kernels/upsample2x_nearest/upsample2x_nearest.h"

namespace egp::kernels {

void upsample2x_nearest_avx2(const Upsample2xParams& params, const float* in, float* out, int row_begin,
                               int row_end) {
  using namespace internal;
  const size_t c_count = static_cast<size_t>(params.channels);
  const size_t c_main = c_count & ~static_cast<size_t>(7);
  const __m256i tail = tail_mask_avx2(c_count - c_main);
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
      for (size_t c = 0; c < c_main; c += 8) {
        const __m256 v = _mm256_loadu_ps(s + c);
        _mm256_storeu_ps(d0 + c, v);
        if (pair) _mm256_storeu_ps(d1 + c, v);
      }
      if (c_main != c_count) {
        const __m256 v = _mm256_maskload_ps(s + c_main, tail);
        _mm256_maskstore_ps(d0 + c_main, tail, v);
        if (pair) _mm256_maskstore_ps(d1 + c_main, tail, v);
      }
    }
  }
}

}  // namespace egp::kernels

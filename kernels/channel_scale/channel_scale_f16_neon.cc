// FP16 twin: 8 channels per FMUL (one rounding, exact like the ref).
#include "kernels/channel_scale/channel_scale.h"
#include "kernels/internal/math_neon_f16.h"

namespace egp::kernels {

void channel_scale_f16_neon(const uint16_t* x, const uint16_t* scale, uint16_t* y, int channels, size_t pixel_begin,
                            size_t pixel_end) {
  using namespace internal;
  const size_t c_count = static_cast<size_t>(channels);
  for (size_t p = pixel_begin; p < pixel_end; ++p) {
    const uint16_t* xp = x + p * c_count;
    uint16_t* yp = y + p * c_count;
    size_t c = 0;
    for (; c + 8 <= c_count; c += 8) store_f16x8(yp + c, vmulq_f16(load_f16x8(xp + c), load_f16x8(scale + c)));
    if (c < c_count) {
      const size_t n = c_count - c;
      store_partial_f16x8(yp + c, vmulq_f16(load_partial_f16x8(xp + c, n), load_partial_f16x8(scale + c, n)), n);
    }
  }
}

}  // namespace egp::kernels

// y[p, c] = x[p, c] * scale[c], written once over the SIMD vocabulary: per pixel, full vectors of
// channels, then a partial one (its scale loaded once per call). One rounding, exact like the ref.
#include "kernels/channel_scale/channel_scale.h"
#include "kernels/simd/simd.h"

namespace egp::kernels {

void EGP_KERNEL(channel_scale)(const simd::Elem* x, const simd::Elem* scale, simd::Elem* y, int channels,
                               size_t pixel_begin, size_t pixel_end) {
  using namespace simd;
  const size_t c_count = static_cast<size_t>(channels);
  const size_t c_main = c_count - c_count % kWidth;
  const Tail rest = tail(c_count - c_main);
  const Vec scale_rest = c_main < c_count ? load(scale + c_main, rest) : zero();
  const Elem* xp = x + pixel_begin * c_count;
  Elem* yp = y + pixel_begin * c_count;
  for (size_t p = pixel_begin; p < pixel_end; ++p, xp += c_count, yp += c_count) {
    for (size_t c = 0; c < c_main; c += kWidth) store(yp + c, mul(load(xp + c), load(scale + c)));
    if (c_main < c_count) store(yp + c_main, mul(load(xp + c_main, rest), scale_rest), rest);
  }
}

}  // namespace egp::kernels

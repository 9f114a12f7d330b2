// Reference twins: the spec.
#include "kernels/channel_scale/channel_scale.h"
#include "kernels/half.h"

namespace egp::kernels {
namespace {

template <typename Element>
void scale_loop(const Element* x, const Element* scale, Element* y, int channels, size_t pixel_begin, size_t pixel_end) {
  const size_t c_count = static_cast<size_t>(channels);
  for (size_t p = pixel_begin; p < pixel_end; ++p) {
    for (size_t c = 0; c < c_count; ++c)
      y[p * c_count + c] = from_float<Element>(to_float(x[p * c_count + c]) * to_float(scale[c]));  // exact for halves
  }
}

}  // namespace

void channel_scale_ref(const float* x, const float* scale, float* y, int channels, size_t pixel_begin,
                       size_t pixel_end) {
  scale_loop(x, scale, y, channels, pixel_begin, pixel_end);
}

void channel_scale_ref_f16(const uint16_t* x, const uint16_t* scale, uint16_t* y, int channels, size_t pixel_begin,
                           size_t pixel_end) {
  scale_loop(x, scale, y, channels, pixel_begin, pixel_end);
}

}  // namespace egp::kernels

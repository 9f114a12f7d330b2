// Reference twins: the spec.
#include "kernels/upsample2x_nearest/upsample2x_nearest.h"

#include <cstddef>

namespace egp::kernels {
namespace {

template <typename Element>
void upsample_loop(const Upsample2xParams& params, const Element* in, Element* out, int row_begin, int row_end) {
  const size_t c_count = static_cast<size_t>(params.channels);
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < params.out_w; ++x) {
      const size_t src = (static_cast<size_t>(y / 2) * static_cast<size_t>(params.in_w) + static_cast<size_t>(x / 2)) * c_count;
      const size_t dst = (static_cast<size_t>(y) * static_cast<size_t>(params.out_w) + static_cast<size_t>(x)) * c_count;
      for (size_t c = 0; c < c_count; ++c) out[dst + c] = in[src + c];
    }
  }
}

}  // namespace

void upsample2x_nearest_ref(const Upsample2xParams& params, const float* in, float* out, int row_begin, int row_end) {
  upsample_loop(params, in, out, row_begin, row_end);
}

void upsample2x_nearest_ref_f16(const Upsample2xParams& params, const uint16_t* in, uint16_t* out, int row_begin,
                                int row_end) {
  upsample_loop(params, in, out, row_begin, row_end);
}

}  // namespace egp::kernels

// Reference twins: the spec. Double accumulation.
#include "kernels/global_average_pool/global_average_pool.h"
#include "kernels/half.h"

namespace egp::kernels {
namespace {

template <typename Element>
void pool_loop(const Element* x, size_t pixels, int channels, Element* out, int channel_begin, int channel_end) {
  const size_t c_count = static_cast<size_t>(channels);
  for (int c = channel_begin; c < channel_end; ++c) {
    double sum = 0.0;
    for (size_t p = 0; p < pixels; ++p) sum += to_float(x[p * c_count + static_cast<size_t>(c)]);
    out[c] = from_double<Element>(sum / static_cast<double>(pixels));
  }
}

}  // namespace

void global_average_pool_ref(const float* x, size_t pixels, int channels, float* out, int channel_begin,
                         int channel_end) {
  pool_loop(x, pixels, channels, out, channel_begin, channel_end);
}

void global_average_pool_ref_f16(const uint16_t* x, size_t pixels, int channels, uint16_t* out, int channel_begin,
                             int channel_end) {
  pool_loop(x, pixels, channels, out, channel_begin, channel_end);
}

}  // namespace egp::kernels

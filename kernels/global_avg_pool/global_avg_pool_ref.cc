// Reference twin: the spec. Double accumulation.
#include "kernels/global_avg_pool/global_avg_pool.h"

namespace egp::kernels {

void global_avg_pool_ref(const float* x, size_t pixels, int channels, float* out, int channel_begin,
                         int channel_end) {
  const size_t c_count = static_cast<size_t>(channels);
  for (int c = channel_begin; c < channel_end; ++c) {
    double sum = 0.0;
    for (size_t p = 0; p < pixels; ++p) sum += x[p * c_count + static_cast<size_t>(c)];
    out[c] = static_cast<float>(sum / static_cast<double>(pixels));
  }
}

}  // namespace egp::kernels

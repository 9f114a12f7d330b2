// Global average pooling over the spatial dimensions of an NHWC tensor (the SE squeeze).
#pragma once

#include <cstddef>
#include <cstdint>

namespace egp::kernels {

// out[c] = (1 / pixels) * sum_p x[p * channels + c] for c in [channel_begin, channel_end), where
// pixels = h * w >= 1. `out` is indexed by absolute channel. Disjoint channel ranges may run
// concurrently. The ref sums in double; the optimized twins sum blocks of 64 pixels in float and
// add the block sums with Kahan compensation, so they agree to ~1e-7 relative to mean|x| at any
// h * w (tests/kernels/global_average_pool_test.cc).
using GlobalAveragePoolFn = void (*)(const float* x, size_t pixels, int channels, float* out, int channel_begin,
                                 int channel_end);

void global_average_pool_ref(const float* x, size_t pixels, int channels, float* out, int channel_begin,
                         int channel_end);

// fp16 storage: the mean of the halves rounded to half; the ref sums in double, _neon_f16 in fp32.
using GlobalAveragePoolF16Fn = void (*)(const uint16_t* x, size_t pixels, int channels, uint16_t* out, int channel_begin,
                                    int channel_end);
void global_average_pool_ref_f16(const uint16_t* x, size_t pixels, int channels, uint16_t* out, int channel_begin,
                             int channel_end);

}  // namespace egp::kernels

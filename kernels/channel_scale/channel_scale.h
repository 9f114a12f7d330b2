// Per-channel scale (the squeeze-and-excitation gate): y[p, c] = x[p, c] * scale[c] on an NHWC
// tensor seen as pixels x channels.
#pragma once

#include <cstddef>
#include <cstdint>

namespace egp::kernels {

// For pixels p in [pixel_begin, pixel_end) and every c < channels:
//   y[p * channels + c] = x[p * channels + c] * scale[c].
// In place (x == y) is allowed; otherwise x, y and scale must not overlap. Disjoint pixel ranges
// may run concurrently. Exact (one rounding, as in the ref).
using ChannelScaleFn = void (*)(const float* x, const float* scale, float* y, int channels, size_t pixel_begin,
                                size_t pixel_end);

void channel_scale_ref(const float* x, const float* scale, float* y, int channels, size_t pixel_begin,
                       size_t pixel_end);

// fp16 storage: the product rounded to half once (exact twins).
using ChannelScaleF16Fn = void (*)(const uint16_t* x, const uint16_t* scale, uint16_t* y, int channels,
                                   size_t pixel_begin, size_t pixel_end);
void channel_scale_ref_f16(const uint16_t* x, const uint16_t* scale, uint16_t* y, int channels, size_t pixel_begin,
                           size_t pixel_end);

}  // namespace egp::kernels

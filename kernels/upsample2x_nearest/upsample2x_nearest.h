// Nearest-neighbour 2x upsampling of an NHWC tensor: out[y, x, c] = in[y / 2, x / 2, c].
#pragma once

#include <cstdint>

namespace egp::kernels {

struct Upsample2xParams {
  int in_h, in_w, channels;
  int out_h, out_w;  // 2*in_h x 2*in_w in the network; any out with in_h >= ceil(out_h/2), in_w >= ceil(out_w/2)
};

// Writes output rows [row_begin, row_end), 0 <= row_begin <= row_end <= out_h. `in` and `out`
// must not overlap. Disjoint row ranges may run concurrently. Exact (a copy).
using Upsample2xNearestFn = void (*)(const Upsample2xParams& params, const float* in, float* out, int row_begin,
                                     int row_end);

void upsample2x_nearest_ref(const Upsample2xParams& params, const float* in, float* out, int row_begin, int row_end);

// fp16 storage; exact (a copy of the half bits).
using Upsample2xNearestF16Fn = void (*)(const Upsample2xParams& params, const uint16_t* in, uint16_t* out,
                                        int row_begin, int row_end);
void upsample2x_nearest_ref_f16(const Upsample2xParams& params, const uint16_t* in, uint16_t* out, int row_begin,
                                int row_end);

}  // namespace egp::kernels

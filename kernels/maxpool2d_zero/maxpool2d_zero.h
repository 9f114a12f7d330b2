// 2-D max pooling with ZERO padding on an NHWC tensor: padded cells take part in the max as 0,
// as with F.pad(x, pads) followed by an unpadded MaxPool2d (the Zylo117 EfficientDet pools). This is
// not XNNPACK's max-pool padding, which ignores padded cells (-inf semantics).
#pragma once

#include <cstdint>

namespace egp::kernels {

struct MaxPoolParams {
  int in_h, in_w, channels;
  int out_h, out_w;
  int kernel_h, kernel_w;
  int stride_h, stride_w;
  // Padding before the first row / column. The padding after is implied by out_h / out_w: every
  // window cell outside the input is a zero cell.
  int pad_top, pad_left;
};

// out = (in + pad_before + pad_after - kernel) / stride + 1 in each dimension.
MaxPoolParams maxpool_params_explicit(int in_h, int in_w, int channels, int kernel_h, int kernel_w, int stride_h,
                                      int stride_w, int pad_top, int pad_left, int pad_bottom, int pad_right);

// TF "SAME": out = ceil(in / stride), pad_total = max((out - 1) * stride + kernel - in, 0),
// pad_before = pad_total / 2, the rest after (so 3x3 s2 on an even size pads (0, 1)).
MaxPoolParams maxpool_params_same(int in_h, int in_w, int channels, int kernel_h, int kernel_w, int stride_h,
                                  int stride_w);

// The TF "SAME" padding before the first element for one dimension.
int same_pad_before(int in_size, int out_size, int kernel, int stride);

// True for the BiFPN pool: 3x3, stride 2, TF-SAME output size and padding. The SIMD twins run it
// through weighted_sum's pool transform (one input, weight 1: exact), which reuses the column maxima
// between neighbouring windows.
bool maxpool_is_same_3x3s2(const MaxPoolParams& params);

// Writes output rows [row_begin, row_end), 0 <= row_begin <= row_end <= out_h:
//   out[y, x, c] = max over the kernel window at (y * stride_h - pad_top, x * stride_w - pad_left)
//   of in[., ., c], where cells outside the input count as 0.
// A window with a NaN gives NaN. `in` and `out` must not overlap. Disjoint row ranges may run
// concurrently. Exact (no arithmetic).
using MaxPool2dZeroFn = void (*)(const MaxPoolParams& params, const float* in, float* out, int row_begin,
                                 int row_end);

void maxpool2d_zero_ref(const MaxPoolParams& params, const float* in, float* out, int row_begin, int row_end);

// fp16 storage; exact like the float twins.
using MaxPool2dZeroF16Fn = void (*)(const MaxPoolParams& params, const uint16_t* in, uint16_t* out, int row_begin,
                                    int row_end);
void maxpool2d_zero_ref_f16(const MaxPoolParams& params, const uint16_t* in, uint16_t* out, int row_begin, int row_end);

}  // namespace egp::kernels

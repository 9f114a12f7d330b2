// Shape helpers of the max-pool (plain code, compiled once).
#include <algorithm>

#include "kernels/maxpool2d_zero/maxpool2d_zero.h"

namespace egp::kernels {

MaxPoolParams maxpool_params_explicit(int in_h, int in_w, int channels, int kernel_h, int kernel_w, int stride_h,
                                      int stride_w, int pad_top, int pad_left, int pad_bottom, int pad_right) {
  MaxPoolParams p{};
  p.in_h = in_h;
  p.in_w = in_w;
  p.channels = channels;
  p.kernel_h = kernel_h;
  p.kernel_w = kernel_w;
  p.stride_h = stride_h;
  p.stride_w = stride_w;
  p.pad_top = pad_top;
  p.pad_left = pad_left;
  p.out_h = (in_h + pad_top + pad_bottom - kernel_h) / stride_h + 1;
  p.out_w = (in_w + pad_left + pad_right - kernel_w) / stride_w + 1;
  return p;
}

int same_pad_before(int in_size, int out_size, int kernel, int stride) {
  const int total = (out_size - 1) * stride + kernel - in_size;
  return total > 0 ? total / 2 : 0;
}

MaxPoolParams maxpool_params_same(int in_h, int in_w, int channels, int kernel_h, int kernel_w, int stride_h,
                                  int stride_w) {
  const int out_h = (in_h + stride_h - 1) / stride_h;
  const int out_w = (in_w + stride_w - 1) / stride_w;
  const int pad_h = std::max((out_h - 1) * stride_h + kernel_h - in_h, 0);
  const int pad_w = std::max((out_w - 1) * stride_w + kernel_w - in_w, 0);
  return maxpool_params_explicit(in_h, in_w, channels, kernel_h, kernel_w, stride_h, stride_w, pad_h / 2, pad_w / 2,
                                 pad_h - pad_h / 2, pad_w - pad_w / 2);
}

bool maxpool_is_same_3x3s2(const MaxPoolParams& p) {
  return p.kernel_h == 3 && p.kernel_w == 3 && p.stride_h == 2 && p.stride_w == 2 && p.out_h == (p.in_h + 1) / 2 &&
         p.out_w == (p.in_w + 1) / 2 && p.pad_top == same_pad_before(p.in_h, p.out_h, 3, 2) &&
         p.pad_left == same_pad_before(p.in_w, p.out_w, 3, 2);
}

}  // namespace egp::kernels

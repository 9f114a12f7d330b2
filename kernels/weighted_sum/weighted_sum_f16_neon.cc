// FP16 twin: per output pixel, 8 channels at a time, each input's transformed value (identity,
// nearest 2x, or the zero-padded 3x3 s2 max) FMA'd into a half accumulator; swish widened to fp32.
#include <cstddef>

#include "kernels/internal/math_neon_f16.h"
#include "kernels/internal/window.h"
#include "kernels/maxpool2d_zero/maxpool2d_zero.h"
#include "kernels/weighted_sum/weighted_sum.h"

namespace egp::kernels {
namespace {

// The transformed value of input `in` at output (y, x), channels [c, c + n).
float16x8_t source_f16x8(const WeightedSumInputOf<uint16_t>& in, int out_h, int out_w, size_t c_count, int y, int x,
                         size_t c, size_t n) {
  using namespace internal;
  auto cell = [&](int iy, int ix) {
    const uint16_t* p = in.data + (static_cast<size_t>(iy) * static_cast<size_t>(in.w) + static_cast<size_t>(ix)) * c_count + c;
    return n == 8 ? load_f16x8(p) : load_partial_f16x8(p, n);
  };
  switch (in.transform) {
    case FuseTransform::kIdentity:
      return cell(y, x);
    case FuseTransform::kUpsample2x:
      return cell(y / 2, x / 2);
    case FuseTransform::kMaxPool3x3s2:
      break;
  }
  const WindowSpan wy = clip_window(2 * y - same_pad_before(in.h, out_h, 3, 2), 3, in.h);
  const WindowSpan wx = clip_window(2 * x - same_pad_before(in.w, out_w, 3, 2), 3, in.w);
  const uint16_t init = wy.padded || wx.padded ? 0 : 0xfc00;  // padded cells are zeros; else -inf
  float16x8_t m = vreinterpretq_f16_u16(vdupq_n_u16(init));
  for (int r = 0; r < wy.count; ++r)
    for (int k = 0; k < wx.count; ++k) m = vmaxq_f16(m, cell(wy.begin + r, wx.begin + k));
  return m;
}

}  // namespace

void weighted_sum_f16_neon(const WeightedSumF16Params& p, uint16_t* out, int row_begin, int row_end) {
  using namespace internal;
  const size_t c_count = static_cast<size_t>(p.channels);
  float16_t weights[kMaxWeightedSumInputs];
  for (int i = 0; i < p.count; ++i) weights[i] = static_cast<float16_t>(p.inputs[i].weight);
  const bool swish = p.activation == Activation::kSwish;
  for (int y = row_begin; y < row_end; ++y) {
    uint16_t* dst = out + static_cast<size_t>(y) * static_cast<size_t>(p.out_w) * c_count;
    for (int x = 0; x < p.out_w; ++x, dst += c_count) {
      for (size_t c = 0; c < c_count; c += 8) {
        const size_t n = c_count - c < 8 ? c_count - c : 8;
        float16x8_t acc = vmulq_n_f16(source_f16x8(p.inputs[0], p.out_h, p.out_w, c_count, y, x, c, n), weights[0]);
        for (int i = 1; i < p.count; ++i)
          acc = vfmaq_n_f16(acc, source_f16x8(p.inputs[i], p.out_h, p.out_w, c_count, y, x, c, n), weights[i]);
        acc = activate_f16x8(acc, swish);
        if (n == 8) {
          store_f16x8(dst + c, acc);
        } else {
          store_partial_f16x8(dst + c, acc, n);
        }
      }
    }
  }
}

}  // namespace egp::kernels

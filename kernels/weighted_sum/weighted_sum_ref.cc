// Reference twins: the spec. Every output element is computed on its own: each transform from its
// definition, the sum and the activation in double, one rounding at the end (to float or half).
#include <cstddef>
#include <limits>

#include "kernels/half.h"
#include "kernels/maxpool2d_zero/maxpool2d_zero.h"
#include "kernels/swish/swish.h"
#include "kernels/weighted_sum/weighted_sum.h"

namespace egp::kernels {
namespace {

template <typename Element>
float input_at(const WeightedSumInputOf<Element>& in, int out_h, int out_w, int channels, int y, int x, int c) {
  const size_t c_count = static_cast<size_t>(channels);
  auto at = [&](int iy, int ix) {
    return to_float(in.data[(static_cast<size_t>(iy) * static_cast<size_t>(in.w) + static_cast<size_t>(ix)) * c_count +
                            static_cast<size_t>(c)]);
  };
  switch (in.transform) {
    case FuseTransform::kIdentity:
      return at(y, x);
    case FuseTransform::kUpsample2x:
      return at(y / 2, x / 2);
    case FuseTransform::kMaxPool3x3s2: {
      const int pad_top = same_pad_before(in.h, out_h, 3, 2);
      const int pad_left = same_pad_before(in.w, out_w, 3, 2);
      float m = -std::numeric_limits<float>::infinity();
      for (int ky = 0; ky < 3; ++ky) {
        for (int kx = 0; kx < 3; ++kx) {
          const int iy = 2 * y - pad_top + ky;
          const int ix = 2 * x - pad_left + kx;
          const float v = (iy >= 0 && iy < in.h && ix >= 0 && ix < in.w) ? at(iy, ix) : 0.0f;
          if (v != v) return v;
          if (v > m) m = v;
        }
      }
      return m;
    }
  }
  return std::numeric_limits<float>::quiet_NaN();
}

template <typename Element>
void weighted_sum_loop(const WeightedSumParamsOf<Element>& p, Element* out, int row_begin, int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < p.out_w; ++x) {
      for (int c = 0; c < p.channels; ++c) {
        double sum = 0.0;
        for (int i = 0; i < p.count; ++i) {
          sum += static_cast<double>(p.inputs[i].weight) *
                 static_cast<double>(input_at(p.inputs[i], p.out_h, p.out_w, p.channels, y, x, c));
        }
        if (p.activation == Activation::kSwish) sum = swish_reference(sum);
        out[(static_cast<size_t>(y) * static_cast<size_t>(p.out_w) + static_cast<size_t>(x)) *
                static_cast<size_t>(p.channels) +
            static_cast<size_t>(c)] = from_double<Element>(sum);
      }
    }
  }
}

}  // namespace

void weighted_sum_ref(const WeightedSumParams& p, float* out, int row_begin, int row_end) {
  weighted_sum_loop(p, out, row_begin, row_end);
}

void weighted_sum_ref_f16(const WeightedSumF16Params& p, uint16_t* out, int row_begin, int row_end) {
  weighted_sum_loop(p, out, row_begin, row_end);
}

}  // namespace egp::kernels

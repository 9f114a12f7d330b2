// Portable twin: per output pixel, each input is accumulated into the output channels (a
// contiguous, vectorisable loop for identity / upsample), then the activation is applied.
#include <cstddef>

#include "kernels/internal/fuse_sources.h"
#include "kernels/internal/math_scalar.h"
#include "kernels/weighted_sum/weighted_sum.h"

namespace egp::kernels {

void weighted_sum_scalar(const WeightedSumParams& p, float* out, int row_begin, int row_end) {
  using namespace internal;
  const FusePlan plan = make_fuse_plan(p);
  const size_t c_count = plan.c_count;
  for (int y = row_begin; y < row_end; ++y) {
    const FuseRow row = make_fuse_row(p, plan, y);
    float* dst = out + static_cast<size_t>(y) * static_cast<size_t>(p.out_w) * c_count;
    for (int x = 0; x < p.out_w; ++x, dst += c_count) {
      FuseSource src[kMaxWeightedSumInputs];
      make_fuse_sources(p, plan, row, x, src);
      for (int i = 0; i < plan.count; ++i) {
        const FuseSource& s = src[i];
        const float w = plan.weight[i];
        if (s.cells == 1 && !s.padded) {
          const float* a = s.cell[0];
          if (i == 0) {
            for (size_t c = 0; c < c_count; ++c) dst[c] = w * a[c];
          } else {
            for (size_t c = 0; c < c_count; ++c) dst[c] += w * a[c];
          }
          continue;
        }
        for (size_t c = 0; c < c_count; ++c) {
          float m = s.padded ? 0.0f : -kPosInf;
          for (int k = 0; k < s.cells; ++k) m = max_nan_scalar(m, s.cell[k][c]);
          dst[c] = i == 0 ? w * m : dst[c] + w * m;
        }
      }
      if (p.activation == Activation::kSwish) {
        for (size_t c = 0; c < c_count; ++c) dst[c] = swish_scalar_value(dst[c]);
      }
    }
  }
}

}  // namespace egp::kernels

// The fused BiFPN node ("fast normalized fusion"): out = act(sum_i w_i * T_i(in_i)), with 1 to 3
// NHWC inputs, each brought to the output size by its own transform, in one pass over memory.
#pragma once

#include <cstdint>

#include "kernels/activation.h"
#include "kernels/maxpool2d_zero/maxpool2d_zero.h"

namespace egp::kernels {

enum class FuseTransform {
  kIdentity,    // input is out_h x out_w: T(in)[y, x] = in[y, x]
  kUpsample2x,  // nearest: T(in)[y, x] = in[y / 2, x / 2]; needs h >= ceil(out_h / 2), w >= ceil(out_w / 2)
  // 3x3 stride-2 max-pool with ZERO TF-SAME padding: out_h must be ceil(h / 2);
  // pad_total = max((out_h - 1) * 2 + 3 - h, 0), pad_top = pad_total / 2, the rest at the bottom
  // (same for the width). Padded cells are 0. A window with a NaN gives NaN.
  kMaxPool3x3s2,
};

inline constexpr int kMaxWeightedSumInputs = 3;

// Element is float, or uint16_t for the fp16 twins (IEEE half bits).
template <typename Element>
struct WeightedSumInputOf {
  const Element* data;  // h x w x channels, contiguous
  int h, w;
  FuseTransform transform;
  float weight;  // already normalized by the converter (w_i / (sum_j w_j + eps))
};

template <typename Element>
struct WeightedSumParamsOf {
  int out_h, out_w, channels;
  int count;  // 1..kMaxWeightedSumInputs inputs are used
  WeightedSumInputOf<Element> inputs[kMaxWeightedSumInputs];
  Activation activation;  // kSwish in the network
};

using WeightedSumInput = WeightedSumInputOf<float>;
using WeightedSumParams = WeightedSumParamsOf<float>;
using WeightedSumF16Params = WeightedSumParamsOf<uint16_t>;

// Writes output rows [row_begin, row_end), 0 <= row_begin <= row_end <= out_h, of the
// out_h x out_w x channels tensor `out`. `out` must not overlap any input. Disjoint row ranges
// may run concurrently. The ref sums in double; the optimized twins in float (FMA): for inputs of
// magnitude <= 3 and weights summing to ~1 they agree to |err| <= 4e-7 + 5e-7 * |ref|
// (tests/kernels/weighted_sum_test.cc). NaN in any input cell that reaches an output gives NaN.
using WeightedSumFn = void (*)(const WeightedSumParams& params, float* out, int row_begin, int row_end);

void weighted_sum_ref(const WeightedSumParams& params, float* out, int row_begin, int row_end);

// fp16 storage. The ref sums in double and rounds once; _neon_f16 (ARMv8.2 FP16) sums in half
// FMA: within a few half ulps of the sum of |w_i * T_i(in_i)| (tests/kernels/f16_kernels_test.cc).
using WeightedSumF16Fn = void (*)(const WeightedSumF16Params& params, uint16_t* out, int row_begin, int row_end);
void weighted_sum_ref_f16(const WeightedSumF16Params& params, uint16_t* out, int row_begin, int row_end);

// A 3x3 s2 TF-SAME zero-padded max-pool (maxpool_is_same_3x3s2) as a one-input weighted sum with
// weight 1 and no activation, which computes exactly the same values.
template <typename Element>
WeightedSumParamsOf<Element> maxpool_as_weighted_sum(const MaxPoolParams& p, const Element* in) {
  WeightedSumParamsOf<Element> w{};
  w.out_h = p.out_h;
  w.out_w = p.out_w;
  w.channels = p.channels;
  w.count = 1;
  w.inputs[0] = {in, p.in_h, p.in_w, FuseTransform::kMaxPool3x3s2, 1.0f};
  w.activation = Activation::kNone;
  return w;
}

}  // namespace egp::kernels

// Dense and depthwise convolutions run as XNNPACK NHWC convolution operators (one, or one per
// depthwise multiple), created and set up once at prepare (weights are packed then), followed by
// our activation pass for the activations XNNPACK cannot fuse (sigmoid, swish).
#pragma once

#include <xnnpack.h>

#include <limits>
#include <vector>

#include "runtime/ops/activation_pass.h"
#include "runtime/ops/prepared_op.h"

namespace egp {

struct ConvolutionSpec {
  int kernel_h, kernel_w, stride_h, stride_w;
  int pad_top, pad_left, pad_bottom, pad_right;
  int groups;
  bool depthwise;
  int multiplier;  // depthwise outputs per input channel (1 for dense)
  int weights, bias;  // buffer indices (bias -1 = none)
  fb::Activation activation;
};

// Creation flags of every XNNPACK operator: no XNN_FLAG_YIELD_WORKERS, so its workers keep
// spinning for the frame's next op, as with our own ops (kPoolFlags).
inline constexpr uint32_t kXnnOperatorFlags = 0;

Status create_xnn_convolution(const OpContext& ctx, const ConvolutionSpec& spec, std::unique_ptr<PreparedOp>* out);

// Owns an xnn_operator_t.
class XnnOperator {
 public:
  XnnOperator() = default;
  explicit XnnOperator(xnn_operator_t op) : op_(op) {}
  ~XnnOperator() { reset(); }
  XnnOperator(XnnOperator&& o) noexcept : op_(o.op_) { o.op_ = nullptr; }
  XnnOperator& operator=(XnnOperator&& o) noexcept {
    if (this != &o) {
      reset();
      op_ = o.op_;
      o.op_ = nullptr;
    }
    return *this;
  }
  xnn_operator_t get() const { return op_; }
  void reset() {
    if (op_) xnn_delete_operator(op_);
    op_ = nullptr;
  }

 private:
  xnn_operator_t op_ = nullptr;
};

Status xnn_check(xnn_status status, const OpContext& ctx, const char* call);

// XNNPACK's create call (create_fn: xnn_create_convolution2d_nhwc_f32 or _f16) for `spec` over
// `cin` input channels, one operator writing `op_out` of the `cout` channels of each output pixel
// (all of them, or one depthwise multiple), clamped below at 0 for a fused relu.
template <typename CreateFn, typename Weight>
xnn_status create_convolution_operator(CreateFn create_fn, const ConvolutionSpec& s, size_t cin, size_t op_out, size_t cout,
                                       const Weight* weights, const Weight* bias, uint32_t flags, xnn_operator_t* op) {
  const size_t groups = s.depthwise ? cin : static_cast<size_t>(s.groups);
  const float inf = std::numeric_limits<float>::infinity();
  const float out_min = s.activation == fb::Activation::RELU ? 0.0f : -inf;
  return create_fn(static_cast<uint32_t>(s.pad_top), static_cast<uint32_t>(s.pad_right), static_cast<uint32_t>(s.pad_bottom),
                   static_cast<uint32_t>(s.pad_left), static_cast<uint32_t>(s.kernel_h), static_cast<uint32_t>(s.kernel_w),
                   static_cast<uint32_t>(s.stride_h), static_cast<uint32_t>(s.stride_w), 1, 1, static_cast<uint32_t>(groups),
                   cin / groups, op_out / groups, cin, cout, weights, bias, out_min, inf, flags, op);
}

// XNNPACK's f32 operators read fp32 weights: a FLOAT32 buffer is returned as mapped; a FLOAT16
// one is widened into `scratch`, which only has to live until the operator has packed it.
// nullptr for buffer -1 (no bias).
const float* float_weights(const Model& model, int buffer, std::vector<float>* scratch);

}  // namespace egp

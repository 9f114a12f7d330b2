// Dense and depthwise convolutions run as XNNPACK NHWC convolution operators (one, or one per
// depthwise multiple), created and set up once at prepare (weights are packed then), followed by
// our activation pass for the activations XNNPACK cannot fuse (sigmoid, swish).
#pragma once

#include <xnnpack.h>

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

// XNNPACK's f32 operators read fp32 weights: a FLOAT32 buffer is returned as mapped; a FLOAT16
// one is widened into `scratch`, which only has to live until the operator has packed it.
// nullptr for buffer -1 (no bias).
const float* float_weights(const Model& model, int buffer, std::vector<float>* scratch);

}  // namespace egp

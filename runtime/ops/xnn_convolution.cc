#include "runtime/ops/xnn_convolution.h"

#include <limits>
#include <vector>

#include "runtime/format/half_float.h"
#include "runtime/ops/output_convolution_f32.h"

namespace egp {
namespace {

class XnnConvolutionOp final : public PreparedOp {
 public:
  XnnConvolutionOp(XnnOperator op, ActivationPass activation) : op_(std::move(op)), activation_(activation) {}

  Status run(pthreadpool_t pool) override {
    EGP_RETURN_IF_ERROR(run_xnn_operator(op_.get(), pool));
    if (activation_.needed()) activation_.run(pool);
    return Status();
  }

 private:
  XnnOperator op_;
  ActivationPass activation_;
};

// XNNPACK's f16 operators read half weights and bias (or fp32 ones for both, with
// XNN_FLAG_FP32_STATIC_WEIGHTS). A FLOAT16 buffer is passed as mapped; a FLOAT32 one beside a
// FLOAT16 one (the converter never writes such a pair) is narrowed into `scratch`.
const void* half_weights(const Model& model, int buffer, std::vector<uint16_t>* scratch) {
  if (buffer < 0) return nullptr;
  if (model.buffer_dtype(buffer) == fb::DataType::FLOAT16) return model.buffer_data(buffer);
  const float* values = model.buffer_floats(buffer);
  scratch->resize(model.buffer_elements(buffer));
  for (size_t i = 0; i < scratch->size(); ++i) (*scratch)[i] = float_to_half_bits(values[i]);
  return scratch->data();
}

}  // namespace

const float* float_weights(const Model& model, int buffer, std::vector<float>* scratch) {
  if (buffer < 0) return nullptr;
  if (model.buffer_dtype(buffer) == fb::DataType::FLOAT32) return model.buffer_floats(buffer);
  const uint8_t* halves = model.buffer_data(buffer);
  scratch->resize(model.buffer_elements(buffer));
  for (size_t i = 0; i < scratch->size(); ++i) (*scratch)[i] = half_bits_to_float(load_half_le(halves + 2 * i));
  return scratch->data();
}

Status xnn_check(xnn_status status, const OpContext& ctx, const char* call) {
  if (status == xnn_status_success) return Status();
  return internal_error(ctx.describe() + ": " + call + " failed with XNNPACK status " + std::to_string(status));
}

Status create_xnn_convolution(const OpContext& ctx, const ConvolutionSpec& s, std::unique_ptr<PreparedOp>* out) {
  if (ctx.half && writes_graph_output(ctx)) return create_output_convolution_f32(ctx, s, out);
  const fb::Tensor& in = ctx.input_tensor(0);
  const fb::Tensor& outt = ctx.output_tensor();
  const size_t cin = static_cast<size_t>(tensor_dim(in, 3)), cout = static_cast<size_t>(tensor_dim(outt, 3));
  const size_t groups = s.depthwise ? cin : static_cast<size_t>(s.groups);
  const float inf = std::numeric_limits<float>::infinity();
  const float out_min = s.activation == fb::Activation::RELU ? 0.0f : -inf;
  uint32_t flags = kXnnOperatorFlags | (s.depthwise ? XNN_FLAG_DEPTHWISE_CONVOLUTION : 0);
  ctx.model->prefetch_buffer(s.weights);
  // Scratch copies only have to live until the operator has packed them.
  std::vector<float> widened_weights, widened_bias;
  std::vector<uint16_t> narrowed_weights, narrowed_bias;
  const void* weights;
  const void* bias;
  if (!ctx.half) {
    weights = float_weights(*ctx.model, s.weights, &widened_weights);
    bias = float_weights(*ctx.model, s.bias, &widened_bias);
  } else if (ctx.model->buffer_dtype(s.weights) == fb::DataType::FLOAT32 &&
             (s.bias < 0 || ctx.model->buffer_dtype(s.bias) == fb::DataType::FLOAT32)) {
    // An fp32 file in an fp16 session: XNNPACK narrows the weights as it packs them.
    weights = ctx.model->buffer_floats(s.weights);
    bias = s.bias >= 0 ? ctx.model->buffer_floats(s.bias) : nullptr;
    flags |= XNN_FLAG_FP32_STATIC_WEIGHTS;
  } else {
    weights = half_weights(*ctx.model, s.weights, &narrowed_weights);
    bias = half_weights(*ctx.model, s.bias, &narrowed_bias);
  }
  xnn_operator_t op = nullptr;
  auto create = [&](auto create_fn, const auto* w, const auto* b) {
    return create_fn(static_cast<uint32_t>(s.pad_top), static_cast<uint32_t>(s.pad_right), static_cast<uint32_t>(s.pad_bottom),
                     static_cast<uint32_t>(s.pad_left), static_cast<uint32_t>(s.kernel_h), static_cast<uint32_t>(s.kernel_w),
                     static_cast<uint32_t>(s.stride_h), static_cast<uint32_t>(s.stride_w), 1, 1, static_cast<uint32_t>(groups),
                     cin / groups, cout / groups, cin, cout, w, b, out_min, inf, flags, &op);
  };
  const size_t h = static_cast<size_t>(tensor_dim(in, 1)), w = static_cast<size_t>(tensor_dim(in, 2));
  if (ctx.half) {
    EGP_RETURN_IF_ERROR(xnn_check(create(xnn_create_convolution2d_nhwc_f16, weights, bias), ctx, "xnn_create_convolution2d_nhwc_f16"));
  } else {
    EGP_RETURN_IF_ERROR(xnn_check(create(xnn_create_convolution2d_nhwc_f32, static_cast<const float*>(weights),
                                         static_cast<const float*>(bias)),
                                  ctx, "xnn_create_convolution2d_nhwc_f32"));
  }
  XnnOperator owned(op);
  if (ctx.half) {
    EGP_RETURN_IF_ERROR(xnn_check(xnn_setup_convolution2d_nhwc_f16(op, 1, h, w, ctx.input_half(0), ctx.output_half(), ctx.threadpool),
                                  ctx, "xnn_setup_convolution2d_nhwc_f16"));
  } else {
    EGP_RETURN_IF_ERROR(xnn_check(xnn_setup_convolution2d_nhwc_f32(op, 1, h, w, ctx.input(0), ctx.output(), ctx.threadpool),
                                  ctx, "xnn_setup_convolution2d_nhwc_f32"));
  }
  // XNNPACK packed its own copy: the mapped weight pages are no longer needed.
  ctx.model->release_buffer(s.weights);
  if (s.bias >= 0) ctx.model->release_buffer(s.bias);
  *out = std::make_unique<XnnConvolutionOp>(std::move(owned), ActivationPass::for_output(ctx, s.activation, tensor_elements(outt)));
  return Status();
}

Status create_conv2d_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  const auto* p = ctx.op->params_as_Conv2D();
  return create_xnn_convolution(ctx,
                                {p->kernel_h(), p->kernel_w(), p->stride_h(), p->stride_w(), p->pad_top(), p->pad_left(),
                                 p->pad_bottom(), p->pad_right(), p->groups(), false, p->weights(), p->bias(),
                                 p->activation()},
                                out);
}

Status create_depthwise_conv2d_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  const auto* p = ctx.op->params_as_DepthwiseConv2D();
  return create_xnn_convolution(ctx,
                                {p->kernel_h(), p->kernel_w(), p->stride_h(), p->stride_w(), p->pad_top(), p->pad_left(),
                                 p->pad_bottom(), p->pad_right(), 1, true, p->weights(), p->bias(), p->activation()},
                                out);
}

}  // namespace egp

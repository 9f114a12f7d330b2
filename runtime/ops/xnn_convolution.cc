#include "runtime/ops/xnn_convolution.h"

#include <cstring>
#include <vector>

#include "base/half_float.h"
#include "runtime/ops/output_convolution_f32.h"

namespace egp {
namespace {

// One XNNPACK operator per depthwise multiple (one for every other convolution), run in turn on
// the same input: each is one parallel region.
class XnnConvolutionOp final : public PreparedOp {
 public:
  XnnConvolutionOp(std::vector<XnnOperator> ops, ActivationPass activation) : ops_(std::move(ops)), activation_(activation) {}

  Status run(pthreadpool_t pool) override {
    for (const XnnOperator& op : ops_) EGP_RETURN_IF_ERROR(run_xnn_operator(op.get(), pool));
    if (activation_.needed()) activation_.run(pool);
    return Status();
  }

 private:
  std::vector<XnnOperator> ops_;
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

// Multiple k of blocked depthwise weights [taps, multiplier * C] as the [taps, C] one depthwise
// operator reads, gathered into `scratch` (live until that operator has packed it).
const void* depthwise_multiple(const void* weights, size_t element_size, size_t taps, size_t channels, size_t multiplier,
                               size_t k, std::vector<uint8_t>* scratch) {
  if (multiplier == 1) return weights;
  const auto* src = static_cast<const uint8_t*>(weights);
  const size_t row = channels * element_size;
  scratch->resize(taps * row);
  for (size_t t = 0; t < taps; ++t) std::memcpy(scratch->data() + t * row, src + (t * multiplier + k) * row, row);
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
  // A depthwise conv sums only its kernel's taps: half accumulation costs it little.
  if (ctx.half && !s.depthwise && writes_graph_output(ctx)) return create_output_convolution_f32(ctx, s, out);
  const fb::Tensor& in = ctx.input_tensor(0);
  const fb::Tensor& outt = ctx.output_tensor();
  const size_t cin = static_cast<size_t>(tensor_dim(in, 3)), cout = static_cast<size_t>(tensor_dim(outt, 3));
  // A depthwise multiplier m runs as m depthwise operators (XNNPACK's depthwise kernel takes one
  // output per group; more make it a per-group GEMM, ~10x slower): operator k writes channels
  // [k*cin, (k+1)*cin) of every output pixel, which is the blocked order of the format.
  const size_t multiplier = s.depthwise ? static_cast<size_t>(s.multiplier) : 1;
  const size_t op_out = s.depthwise ? cin : cout;  // output channels of one operator
  uint32_t flags = kXnnOperatorFlags | (s.depthwise ? XNN_FLAG_DEPTHWISE_CONVOLUTION : 0);
  ctx.model->prefetch_buffer(s.weights);
  // Scratch copies only have to live until the operators have packed them.
  std::vector<float> widened_weights, widened_bias;
  std::vector<uint16_t> narrowed_weights, narrowed_bias;
  const void* weights;
  const void* bias;
  size_t element_size = sizeof(uint16_t);
  if (!ctx.half) {
    weights = float_weights(*ctx.model, s.weights, &widened_weights);
    bias = float_weights(*ctx.model, s.bias, &widened_bias);
    element_size = sizeof(float);
  } else if (ctx.model->buffer_dtype(s.weights) == fb::DataType::FLOAT32 &&
             (s.bias < 0 || ctx.model->buffer_dtype(s.bias) == fb::DataType::FLOAT32)) {
    // An fp32 file in an fp16 session: XNNPACK narrows the weights as it packs them.
    weights = ctx.model->buffer_floats(s.weights);
    bias = s.bias >= 0 ? ctx.model->buffer_floats(s.bias) : nullptr;
    flags |= XNN_FLAG_FP32_STATIC_WEIGHTS;
    element_size = sizeof(float);
  } else {
    weights = half_weights(*ctx.model, s.weights, &narrowed_weights);
    bias = half_weights(*ctx.model, s.bias, &narrowed_bias);
  }
  const size_t h = static_cast<size_t>(tensor_dim(in, 1)), w = static_cast<size_t>(tensor_dim(in, 2));
  const size_t taps = static_cast<size_t>(s.kernel_h) * static_cast<size_t>(s.kernel_w);
  const size_t out_element_size = ctx.half ? sizeof(uint16_t) : sizeof(float);
  std::vector<uint8_t> multiple_weights;
  std::vector<XnnOperator> ops;
  for (size_t k = 0; k < multiplier; ++k) {
    const void* op_weights = depthwise_multiple(weights, element_size, taps, cin, multiplier, k, &multiple_weights);
    const void* op_bias = bias ? static_cast<const uint8_t*>(bias) + k * op_out * element_size : nullptr;
    void* output = reinterpret_cast<uint8_t*>(ctx.output()) + k * op_out * out_element_size;
    xnn_operator_t op = nullptr;
    if (ctx.half) {
      EGP_RETURN_IF_ERROR(xnn_check(create_convolution_operator(xnn_create_convolution2d_nhwc_f16, s, cin, op_out, cout, op_weights,
                                                                op_bias, flags, &op),
                                    ctx, "xnn_create_convolution2d_nhwc_f16"));
    } else {
      EGP_RETURN_IF_ERROR(xnn_check(create_convolution_operator(xnn_create_convolution2d_nhwc_f32, s, cin, op_out, cout,
                                                                static_cast<const float*>(op_weights),
                                                                static_cast<const float*>(op_bias), flags, &op),
                                    ctx, "xnn_create_convolution2d_nhwc_f32"));
    }
    ops.emplace_back(op);
    if (ctx.half) {
      EGP_RETURN_IF_ERROR(xnn_check(
          xnn_setup_convolution2d_nhwc_f16(op, 1, h, w, ctx.input_half(0), static_cast<uint16_t*>(output), ctx.threadpool), ctx,
          "xnn_setup_convolution2d_nhwc_f16"));
    } else {
      EGP_RETURN_IF_ERROR(
          xnn_check(xnn_setup_convolution2d_nhwc_f32(op, 1, h, w, ctx.input(0), static_cast<float*>(output), ctx.threadpool), ctx,
                    "xnn_setup_convolution2d_nhwc_f32"));
    }
  }
  // XNNPACK packed its own copy: the mapped weight pages are no longer needed.
  ctx.model->release_buffer(s.weights);
  if (s.bias >= 0) ctx.model->release_buffer(s.bias);
  *out = std::make_unique<XnnConvolutionOp>(std::move(ops), ActivationPass::for_output(ctx, s.activation, tensor_elements(outt)));
  return Status();
}

Status create_conv2d_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  const auto* p = ctx.op->params_as_Conv2D();
  return create_xnn_convolution(ctx,
                                {p->kernel_h(), p->kernel_w(), p->stride_h(), p->stride_w(), p->pad_top(), p->pad_left(),
                                 p->pad_bottom(), p->pad_right(), p->groups(), false, 1, p->weights(), p->bias(),
                                 p->activation()},
                                out);
}

Status create_depthwise_conv2d_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  const auto* p = ctx.op->params_as_DepthwiseConv2D();
  return create_xnn_convolution(ctx,
                                {p->kernel_h(), p->kernel_w(), p->stride_h(), p->stride_w(), p->pad_top(), p->pad_left(),
                                 p->pad_bottom(), p->pad_right(), 1, true, p->multiplier(), p->weights(), p->bias(),
                                 p->activation()},
                                out);
}

}  // namespace egp

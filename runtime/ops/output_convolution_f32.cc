#include "runtime/ops/output_convolution_f32.h"

#include <vector>

namespace egp {
namespace {

// Halves in, halves out, fp32 in between: the input widened into the session's scratch block,
// XNNPACK's f32 convolution into the rest of it, narrowed into the op's output, then the
// activation pass (in fp16, as every op of the session runs it). The operators are set up when
// the scratch is bound, after every op is created.
class OutputConvolutionF32Op final : public PreparedOp {
 public:
  struct Shape {
    size_t h, w, cin, in_pixels, cout, out_pixels;
  };
  OutputConvolutionF32Op(XnnOperator widen, XnnOperator conv, XnnOperator narrow, Shape shape, const uint16_t* input,
                         uint16_t* output, ActivationPass activation)
      : widen_(std::move(widen)), conv_(std::move(conv)), narrow_(std::move(narrow)), shape_(shape), input_(input),
        output_(output), activation_(activation) {}

  size_t scratch_bytes() const override { return (input_floats() + shape_.out_pixels * shape_.cout) * sizeof(float); }

  Status bind_scratch(void* scratch, pthreadpool_t pool) override {
    float* wide_in = static_cast<float*>(scratch);
    float* wide_out = wide_in + input_floats();
    if (xnn_setup_convert_nc_f16_f32(widen_.get(), shape_.in_pixels, input_, wide_in, pool) != xnn_status_success ||
        xnn_setup_convolution2d_nhwc_f32(conv_.get(), 1, shape_.h, shape_.w, wide_in, wide_out, pool) != xnn_status_success ||
        xnn_setup_convert_nc_f32_f16(narrow_.get(), shape_.out_pixels, wide_out, output_, pool) != xnn_status_success)
      return internal_error("setting up an fp32-accumulating output convolution failed");
    return Status();
  }

  Status run(pthreadpool_t pool) override {
    EGP_RETURN_IF_ERROR(run_xnn_operator(widen_.get(), pool));
    EGP_RETURN_IF_ERROR(run_xnn_operator(conv_.get(), pool));
    EGP_RETURN_IF_ERROR(run_xnn_operator(narrow_.get(), pool));
    if (activation_.needed()) activation_.run(pool);
    return Status();
  }

 private:
  // The input's floats, rounded up to 16 so the output part starts 64-byte aligned.
  size_t input_floats() const { return (shape_.in_pixels * shape_.cin + 15) / 16 * 16; }

  XnnOperator widen_, conv_, narrow_;
  Shape shape_;
  const uint16_t* input_;
  uint16_t* output_;
  ActivationPass activation_;
};

}  // namespace

bool writes_graph_output(const OpContext& ctx) {
  const fb::Model& graph = ctx.model->graph();
  int32_t t = ctx.op->outputs()->Get(0);
  const int32_t base = graph.tensors()->Get(static_cast<uint32_t>(t))->view_of();
  if (base >= 0) t = base;
  for (int32_t o : *graph.outputs())
    if (o == t) return true;
  return false;
}

Status create_output_convolution_f32(const OpContext& ctx, const ConvolutionSpec& s, std::unique_ptr<PreparedOp>* out) {
  const fb::Tensor& in = ctx.input_tensor(0);
  const fb::Tensor& outt = ctx.output_tensor();
  OutputConvolutionF32Op::Shape shape{};
  shape.h = static_cast<size_t>(tensor_dim(in, 1));
  shape.w = static_cast<size_t>(tensor_dim(in, 2));
  shape.cin = static_cast<size_t>(tensor_dim(in, 3));
  shape.in_pixels = shape.h * shape.w;
  shape.cout = static_cast<size_t>(tensor_dim(outt, 3));
  shape.out_pixels = tensor_elements(outt) / shape.cout;
  std::vector<float> widened_weights, widened_bias;
  const float* weights = float_weights(*ctx.model, s.weights, &widened_weights);
  const float* bias = float_weights(*ctx.model, s.bias, &widened_bias);

  xnn_operator_t op = nullptr;
  EGP_RETURN_IF_ERROR(xnn_check(xnn_create_convert_nc_f16_f32(shape.cin, shape.cin, shape.cin, kXnnOperatorFlags, &op), ctx,
                                "xnn_create_convert_nc_f16_f32"));
  XnnOperator widen(op);
  op = nullptr;
  EGP_RETURN_IF_ERROR(xnn_check(create_convolution_operator(xnn_create_convolution2d_nhwc_f32, s, shape.cin, shape.cout, shape.cout,
                                                            weights, bias, kXnnOperatorFlags, &op),
                                ctx, "xnn_create_convolution2d_nhwc_f32"));
  XnnOperator conv(op);
  op = nullptr;
  EGP_RETURN_IF_ERROR(xnn_check(xnn_create_convert_nc_f32_f16(shape.cout, shape.cout, shape.cout, kXnnOperatorFlags, &op), ctx,
                                "xnn_create_convert_nc_f32_f16"));
  XnnOperator narrow(op);
  // XNNPACK packed its own copy: the mapped weight pages are no longer needed.
  ctx.model->release_buffer(s.weights);
  if (s.bias >= 0) ctx.model->release_buffer(s.bias);
  *out = std::make_unique<OutputConvolutionF32Op>(std::move(widen), std::move(conv), std::move(narrow), shape, ctx.input_half(0),
                                                  ctx.output_half(), ActivationPass::for_output(ctx, s.activation, tensor_elements(outt)));
  return Status();
}

}  // namespace egp

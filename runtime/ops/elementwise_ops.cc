// Elementwise ops: Add (+ fused activation), Mul (SE channel gate or same-shape), Sigmoid, Swish.
// All split their work into element (or pixel) tiles over the pool; all may run in place.
#include <xnnpack.h>

#include <limits>

#include "runtime/ops/activation_pass.h"
#include "runtime/ops/op_factories.h"
#include "runtime/ops/xnn_convolution.h"

namespace egp {
namespace {

class AddOp final : public PreparedOp {
 public:
  AddOp(const float* a, const float* b, float* y, size_t n, kernels::Activation act, const kernels::KernelTable* k)
      : a_(a), b_(b), y_(y), n_(n), act_(act), k_(k) {}
  Status run(pthreadpool_t pool) override {
    parallel_for(pool, n_, kElementwiseTile, tile, this);
    return Status();
  }

 private:
  static void tile(void* self, size_t begin, size_t count) {
    auto* p = static_cast<AddOp*>(self);
    p->k_->add(p->a_, p->b_, p->y_, begin, begin + count, p->act_);
  }
  const float *a_, *b_;
  float* y_;
  size_t n_;
  kernels::Activation act_;
  const kernels::KernelTable* k_;
};

// The SE gate: y[p, c] = x[p, c] * s[c].
class ChannelScaleOp final : public PreparedOp {
 public:
  ChannelScaleOp(const float* x, const float* s, float* y, int channels, size_t pixels, const kernels::KernelTable* k)
      : x_(x), s_(s), y_(y), channels_(channels), pixels_(pixels), k_(k) {}
  Status run(pthreadpool_t pool) override {
    const size_t tile_pixels = std::max<size_t>(1, kElementwiseTile / static_cast<size_t>(channels_));
    parallel_for(pool, pixels_, tile_pixels, tile, this);
    return Status();
  }

 private:
  static void tile(void* self, size_t begin, size_t count) {
    auto* p = static_cast<ChannelScaleOp*>(self);
    p->k_->channel_scale(p->x_, p->s_, p->y_, p->channels_, begin, begin + count);
  }
  const float *x_, *s_;
  float* y_;
  int channels_;
  size_t pixels_;
  const kernels::KernelTable* k_;
};

// Same-shape multiply: not used by the reference network, so XNNPACK's operator serves it.
class XnnMultiplyOp final : public PreparedOp {
 public:
  explicit XnnMultiplyOp(XnnOperator op) : op_(std::move(op)) {}
  Status run(pthreadpool_t pool) override {
    return run_xnn_operator(op_.get(), pool);
  }

 private:
  XnnOperator op_;
};

class ActivationOp final : public PreparedOp {
 public:
  ActivationOp(const float* x, ActivationPass pass, float* y, size_t n) : x_(x), y_(y), n_(n), pass_(pass) {}
  Status run(pthreadpool_t pool) override {
    if (x_ != y_) std::copy(x_, x_ + n_, y_);  // only when the planner could not run it in place
    pass_.run(pool);
    return Status();
  }

 private:
  const float* x_;
  float* y_;
  size_t n_;
  ActivationPass pass_;
};

Status create_activation(const OpContext& ctx, fb::Activation act, std::unique_ptr<PreparedOp>* out) {
  const size_t n = tensor_elements(ctx.output_tensor());
  *out = std::make_unique<ActivationOp>(ctx.input(0), ActivationPass(act, ctx.output(), n, ctx.kernels), ctx.output(), n);
  return Status();
}

}  // namespace

Status create_add_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  const fb::Activation act = ctx.op->params_as_Add()->activation();
  if (act != fb::Activation::NONE && act != fb::Activation::SWISH)
    return unsupported(ctx.describe() + ": Add supports no fused activation other than swish");
  *out = std::make_unique<AddOp>(ctx.input(0), ctx.input(1), ctx.output(), tensor_elements(ctx.output_tensor()),
                                 act == fb::Activation::SWISH ? kernels::Activation::kSwish : kernels::Activation::kNone,
                                 ctx.kernels);
  return Status();
}

Status create_mul_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  const fb::Tensor& a = ctx.input_tensor(0);
  const fb::Tensor& b = ctx.input_tensor(1);
  const int channels = tensor_dim(a, 3);
  if (tensor_elements(b) == static_cast<size_t>(channels) && tensor_elements(a) != tensor_elements(b)) {
    *out = std::make_unique<ChannelScaleOp>(ctx.input(0), ctx.input(1), ctx.output(), channels,
                                            tensor_elements(a) / static_cast<size_t>(channels), ctx.kernels);
    return Status();
  }
  const float inf = std::numeric_limits<float>::infinity();
  xnn_operator_t op = nullptr;
  EGP_RETURN_IF_ERROR(xnn_check(xnn_create_multiply_nd_f32(-inf, inf, kXnnOperatorFlags, &op), ctx, "xnn_create_multiply_nd_f32"));
  XnnOperator owned(op);
  const size_t shape[1] = {tensor_elements(a)};
  EGP_RETURN_IF_ERROR(xnn_check(xnn_setup_multiply_nd_f32(op, 1, shape, 1, shape, ctx.input(0), ctx.input(1), ctx.output(),
                                                          ctx.threadpool),
                                ctx, "xnn_setup_multiply_nd_f32"));
  *out = std::make_unique<XnnMultiplyOp>(std::move(owned));
  return Status();
}

Status create_sigmoid_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  return create_activation(ctx, fb::Activation::SIGMOID, out);
}

Status create_swish_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  return create_activation(ctx, fb::Activation::SWISH, out);
}

}  // namespace egp

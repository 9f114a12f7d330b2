// Elementwise ops: Add (+ fused activation), Mul (SE channel gate or same-shape), Sigmoid, Swish.
// All split their work into element (or pixel) tiles over the pool; all may run in place.
#include <xnnpack.h>

#include <limits>

#include "runtime/ops/activation_pass.h"
#include "runtime/ops/op_factories.h"
#include "runtime/ops/xnn_convolution.h"

namespace egp {
namespace {

// Element is float with kernels::KernelTable, or uint16_t (halves) with kernels::HalfKernelTable.
template <typename Element, typename Table>
class AddOp final : public PreparedOp {
 public:
  AddOp(const Element* a, const Element* b, Element* y, size_t n, kernels::Activation act, const Table* k)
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
  const Element *a_, *b_;
  Element* y_;
  size_t n_;
  kernels::Activation act_;
  const Table* k_;
};

// The SE gate: y[p, c] = x[p, c] * s[c].
template <typename Element, typename Table>
class ChannelScaleOp final : public PreparedOp {
 public:
  ChannelScaleOp(const Element* x, const Element* s, Element* y, int channels, size_t pixels, const Table* k)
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
  const Element *x_, *s_;
  Element* y_;
  int channels_;
  size_t pixels_;
  const Table* k_;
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

template <typename Element>
class ActivationOp final : public PreparedOp {
 public:
  ActivationOp(const Element* x, ActivationPass pass, Element* y, size_t n) : x_(x), y_(y), n_(n), pass_(pass) {}
  Status run(pthreadpool_t pool) override {
    if (x_ != y_) std::copy(x_, x_ + n_, y_);  // only when the planner could not run it in place
    pass_.run(pool);
    return Status();
  }

 private:
  const Element* x_;
  Element* y_;
  size_t n_;
  ActivationPass pass_;
};

Status create_activation(const OpContext& ctx, fb::Activation act, std::unique_ptr<PreparedOp>* out) {
  const size_t n = tensor_elements(ctx.output_tensor());
  const ActivationPass pass = ActivationPass::for_output(ctx, act, n);
  if (ctx.half) {
    *out = std::make_unique<ActivationOp<uint16_t>>(ctx.input_half(0), pass, ctx.output_half(), n);
  } else {
    *out = std::make_unique<ActivationOp<float>>(ctx.input(0), pass, ctx.output(), n);
  }
  return Status();
}

}  // namespace

Status create_add_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  const fb::Activation act = ctx.op->params_as_Add()->activation();
  if (act != fb::Activation::NONE && act != fb::Activation::SWISH)
    return unsupported(ctx.describe() + ": Add supports no fused activation other than swish");
  const size_t n = tensor_elements(ctx.output_tensor());
  const kernels::Activation kact = act == fb::Activation::SWISH ? kernels::Activation::kSwish : kernels::Activation::kNone;
  if (ctx.half) {
    *out = std::make_unique<AddOp<uint16_t, kernels::HalfKernelTable>>(ctx.input_half(0), ctx.input_half(1), ctx.output_half(),
                                                                      n, kact, ctx.half_kernels);
  } else {
    *out = std::make_unique<AddOp<float, kernels::KernelTable>>(ctx.input(0), ctx.input(1), ctx.output(), n, kact, ctx.kernels);
  }
  return Status();
}

Status create_mul_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  const fb::Tensor& a = ctx.input_tensor(0);
  const fb::Tensor& b = ctx.input_tensor(1);
  const int channels = tensor_dim(a, 3);
  if (tensor_elements(b) == static_cast<size_t>(channels) && tensor_elements(a) != tensor_elements(b)) {
    const size_t pixels = tensor_elements(a) / static_cast<size_t>(channels);
    if (ctx.half) {
      *out = std::make_unique<ChannelScaleOp<uint16_t, kernels::HalfKernelTable>>(
          ctx.input_half(0), ctx.input_half(1), ctx.output_half(), channels, pixels, ctx.half_kernels);
    } else {
      *out = std::make_unique<ChannelScaleOp<float, kernels::KernelTable>>(ctx.input(0), ctx.input(1), ctx.output(),
                                                                          channels, pixels, ctx.kernels);
    }
    return Status();
  }
  const float inf = std::numeric_limits<float>::infinity();
  const size_t shape[1] = {tensor_elements(a)};
  xnn_operator_t op = nullptr;
  if (ctx.half) {
    EGP_RETURN_IF_ERROR(xnn_check(xnn_create_multiply_nd_f16(-inf, inf, kXnnOperatorFlags, &op), ctx, "xnn_create_multiply_nd_f16"));
    XnnOperator owned(op);
    EGP_RETURN_IF_ERROR(xnn_check(xnn_setup_multiply_nd_f16(op, 1, shape, 1, shape, ctx.input_half(0), ctx.input_half(1),
                                                            ctx.output_half(), ctx.threadpool),
                                  ctx, "xnn_setup_multiply_nd_f16"));
    *out = std::make_unique<XnnMultiplyOp>(std::move(owned));
    return Status();
  }
  EGP_RETURN_IF_ERROR(xnn_check(xnn_create_multiply_nd_f32(-inf, inf, kXnnOperatorFlags, &op), ctx, "xnn_create_multiply_nd_f32"));
  XnnOperator owned(op);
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

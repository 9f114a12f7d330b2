// Spatial ops: MaxPool2D (zero-padded, ours; -inf padded, XNNPACK's), GlobalAveragePool and
// nearest 2x Upsample. Row-parallel over the pool.
#include <xnnpack.h>

#include <limits>

#include "runtime/ops/op_factories.h"
#include "runtime/ops/xnn_convolution.h"

namespace egp {
namespace {

// Output rows per parallel tile for the spatial kernels: small maps still split across threads.
constexpr size_t kRowTile = 2;

// A kernel that writes output rows [begin, end) given its params: split by rows over the pool.
template <typename Params>
using RowKernelFn = void (*)(const Params&, const float*, float*, int, int);

template <typename Params, RowKernelFn<Params> kernels::KernelTable::*Kernel>
class RowParallelOp final : public PreparedOp {
 public:
  RowParallelOp(const Params& p, const float* in, float* out, const kernels::KernelTable* k) : p_(p), in_(in), out_(out), k_(k) {}
  Status run(pthreadpool_t pool) override {
    parallel_for(pool, static_cast<size_t>(p_.out_h), kRowTile, tile, this);
    return Status();
  }

 private:
  static void tile(void* self, size_t begin, size_t count) {
    auto* op = static_cast<RowParallelOp*>(self);
    (op->k_->*Kernel)(op->p_, op->in_, op->out_, static_cast<int>(begin), static_cast<int>(begin + count));
  }
  Params p_;
  const float* in_;
  float* out_;
  const kernels::KernelTable* k_;
};

class XnnRunOp final : public PreparedOp {
 public:
  explicit XnnRunOp(XnnOperator op) : op_(std::move(op)) {}
  Status run(pthreadpool_t pool) override {
    return run_xnn_operator(op_.get(), pool);
  }

 private:
  XnnOperator op_;
};

class GlobalAveragePoolOp final : public PreparedOp {
 public:
  GlobalAveragePoolOp(const float* in, size_t pixels, int channels, float* out, const kernels::KernelTable* k)
      : in_(in), pixels_(pixels), channels_(channels), out_(out), k_(k) {}
  Status run(pthreadpool_t) override {
    // One call: the SE squeeze reads at most a few hundred KB, less than a thread hand-off costs.
    k_->global_avg_pool(in_, pixels_, channels_, out_, 0, channels_);
    return Status();
  }

 private:
  const float* in_;
  size_t pixels_;
  int channels_;
  float* out_;
  const kernels::KernelTable* k_;
};

using ZeroPadMaxPoolOp = RowParallelOp<kernels::MaxPoolParams, &kernels::KernelTable::maxpool2d_zero>;
using UpsampleOp = RowParallelOp<kernels::Upsample2xParams, &kernels::KernelTable::upsample2x_nearest>;

}  // namespace

Status create_max_pool2d_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  const auto* p = ctx.op->params_as_MaxPool2D();
  const fb::Tensor& in = ctx.input_tensor(0);
  const int h = tensor_dim(in, 1), w = tensor_dim(in, 2), c = tensor_dim(in, 3);
  if (p->pad_value() == fb::PadValue::ZERO) {
    const kernels::MaxPoolParams mp = kernels::maxpool_params_explicit(
        h, w, c, p->kernel_h(), p->kernel_w(), p->stride_h(), p->stride_w(), p->pad_top(), p->pad_left(), p->pad_bottom(),
        p->pad_right());
    *out = std::make_unique<ZeroPadMaxPoolOp>(mp, ctx.input(0), ctx.output(), ctx.kernels);
    return Status();
  }
  const float inf = std::numeric_limits<float>::infinity();
  xnn_operator_t op = nullptr;
  EGP_RETURN_IF_ERROR(xnn_check(
      xnn_create_max_pooling2d_nhwc_f32(static_cast<uint32_t>(p->pad_top()), static_cast<uint32_t>(p->pad_right()),
                                        static_cast<uint32_t>(p->pad_bottom()), static_cast<uint32_t>(p->pad_left()),
                                        static_cast<uint32_t>(p->kernel_h()), static_cast<uint32_t>(p->kernel_w()),
                                        static_cast<uint32_t>(p->stride_h()), static_cast<uint32_t>(p->stride_w()), 1, 1,
                                        static_cast<size_t>(c), static_cast<size_t>(c), static_cast<size_t>(c), -inf,
                                        inf, kXnnOperatorFlags, &op),
      ctx, "xnn_create_max_pooling2d_nhwc_f32"));
  XnnOperator owned(op);
  EGP_RETURN_IF_ERROR(xnn_check(xnn_setup_max_pooling2d_nhwc_f32(op, 1, static_cast<size_t>(h), static_cast<size_t>(w),
                                                                 ctx.input(0), ctx.output(), ctx.threadpool),
                                ctx, "xnn_setup_max_pooling2d_nhwc_f32"));
  *out = std::make_unique<XnnRunOp>(std::move(owned));
  return Status();
}

Status create_global_average_pool_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  const fb::Tensor& in = ctx.input_tensor(0);
  *out = std::make_unique<GlobalAveragePoolOp>(ctx.input(0),
                                               static_cast<size_t>(tensor_dim(in, 1)) * static_cast<size_t>(tensor_dim(in, 2)),
                                               tensor_dim(in, 3), ctx.output(), ctx.kernels);
  return Status();
}

Status create_upsample_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  const fb::Tensor& in = ctx.input_tensor(0);
  const fb::Tensor& o = ctx.output_tensor();
  const kernels::Upsample2xParams p{tensor_dim(in, 1), tensor_dim(in, 2), tensor_dim(in, 3), tensor_dim(o, 1), tensor_dim(o, 2)};
  *out = std::make_unique<UpsampleOp>(p, ctx.input(0), ctx.output(), ctx.kernels);
  return Status();
}

}  // namespace egp

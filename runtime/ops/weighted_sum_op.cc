// The fused BiFPN node: act(sum_i w_i * transform_i(in_i)) in one pass, row-parallel.
#include "runtime/ops/op_factories.h"

namespace egp {
namespace {

class WeightedSumOp final : public PreparedOp {
 public:
  WeightedSumOp(const kernels::WeightedSumParams& p, float* out, const kernels::KernelTable* k) : p_(p), out_(out), k_(k) {}
  Status run(pthreadpool_t pool) override {
    parallel_for(pool, static_cast<size_t>(p_.out_h), 1, tile, this);
    return Status();
  }

 private:
  static void tile(void* self, size_t begin, size_t count) {
    auto* op = static_cast<WeightedSumOp*>(self);
    op->k_->weighted_sum(op->p_, op->out_, static_cast<int>(begin), static_cast<int>(begin + count));
  }
  kernels::WeightedSumParams p_;
  float* out_;
  const kernels::KernelTable* k_;
};

kernels::FuseTransform to_kernel_transform(fb::FuseInput t) {
  switch (t) {
    case fb::FuseInput::UPSAMPLE2X: return kernels::FuseTransform::kUpsample2x;
    case fb::FuseInput::MAXPOOL3X3S2: return kernels::FuseTransform::kMaxPool3x3s2;
    default: return kernels::FuseTransform::kIdentity;
  }
}

}  // namespace

Status create_weighted_sum_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  const auto* p = ctx.op->params_as_WeightedSum();
  if (p->activation() != fb::Activation::NONE && p->activation() != fb::Activation::SWISH)
    return unsupported(ctx.describe() + ": WeightedSum supports no activation other than swish");
  const fb::Tensor& o = ctx.output_tensor();
  kernels::WeightedSumParams kp{};
  kp.out_h = tensor_dim(o, 1);
  kp.out_w = tensor_dim(o, 2);
  kp.channels = tensor_dim(o, 3);
  kp.count = static_cast<int>(ctx.op->inputs()->size());
  kp.activation = p->activation() == fb::Activation::SWISH ? kernels::Activation::kSwish : kernels::Activation::kNone;
  for (uint32_t i = 0; i < ctx.op->inputs()->size(); ++i) {
    const fb::Tensor& in = ctx.input_tensor(i);
    kp.inputs[i] = {ctx.input(i), tensor_dim(in, 1), tensor_dim(in, 2), to_kernel_transform(p->transforms()->Get(i)),
                    p->weights()->Get(i)};
  }
  *out = std::make_unique<WeightedSumOp>(kp, ctx.output(), ctx.kernels);
  return Status();
}

}  // namespace egp

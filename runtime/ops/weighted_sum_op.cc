// The fused BiFPN node: act(sum_i w_i * transform_i(in_i)) in one pass, row-parallel.
#include "runtime/ops/op_factories.h"

namespace egp {
namespace {

template <typename Element, typename Table>
class WeightedSumOp final : public PreparedOp {
 public:
  WeightedSumOp(const kernels::WeightedSumParamsOf<Element>& p, Element* out, const Table* k) : p_(p), out_(out), k_(k) {}
  Status run(pthreadpool_t pool) override {
    parallel_for(pool, static_cast<size_t>(p_.out_h), 1, tile, this);
    return Status();
  }

 private:
  static void tile(void* self, size_t begin, size_t count) {
    auto* op = static_cast<WeightedSumOp*>(self);
    op->k_->weighted_sum(op->p_, op->out_, static_cast<int>(begin), static_cast<int>(begin + count));
  }
  kernels::WeightedSumParamsOf<Element> p_;
  Element* out_;
  const Table* k_;
};

kernels::FuseTransform to_kernel_transform(fb::FuseInput t) {
  switch (t) {
    case fb::FuseInput::UPSAMPLE2X: return kernels::FuseTransform::kUpsample2x;
    case fb::FuseInput::MAXPOOL3X3S2: return kernels::FuseTransform::kMaxPool3x3s2;
    default: return kernels::FuseTransform::kIdentity;
  }
}

// The kernel parameters over `data(i)`, the address of input i in the session's precision.
template <typename Element, typename Data>
kernels::WeightedSumParamsOf<Element> weighted_sum_params(const OpContext& ctx, Data data) {
  const auto* p = ctx.op->params_as_WeightedSum();
  const fb::Tensor& o = ctx.output_tensor();
  kernels::WeightedSumParamsOf<Element> kp{};
  kp.out_h = tensor_dim(o, 1);
  kp.out_w = tensor_dim(o, 2);
  kp.channels = tensor_dim(o, 3);
  kp.count = static_cast<int>(ctx.op->inputs()->size());
  kp.activation = p->activation() == fb::Activation::SWISH ? kernels::Activation::kSwish : kernels::Activation::kNone;
  for (uint32_t i = 0; i < ctx.op->inputs()->size(); ++i) {
    const fb::Tensor& in = ctx.input_tensor(i);
    kp.inputs[i] = {data(i), tensor_dim(in, 1), tensor_dim(in, 2), to_kernel_transform(p->transforms()->Get(i)),
                    p->weights()->Get(i)};
  }
  return kp;
}

}  // namespace

Status create_weighted_sum_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  const auto* p = ctx.op->params_as_WeightedSum();
  if (p->activation() != fb::Activation::NONE && p->activation() != fb::Activation::SWISH)
    return unsupported(ctx.describe() + ": WeightedSum supports no activation other than swish");
  if (ctx.half) {
    const auto kp = weighted_sum_params<uint16_t>(ctx, [&](uint32_t i) { return ctx.input_half(i); });
    *out = std::make_unique<WeightedSumOp<uint16_t, kernels::HalfKernelTable>>(kp, ctx.output_half(), ctx.half_kernels);
  } else {
    const auto kp = weighted_sum_params<float>(ctx, [&](uint32_t i) { return ctx.input(i); });
    *out = std::make_unique<WeightedSumOp<float, kernels::KernelTable>>(kp, ctx.output(), ctx.kernels);
  }
  return Status();
}

}  // namespace egp

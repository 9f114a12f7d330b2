#include "runtime/ops/activation_pass.h"

namespace egp {

ActivationPass ActivationPass::for_output(const OpContext& ctx, fb::Activation activation, size_t count) {
  if (ctx.half) return ActivationPass(activation, ctx.output_half(), count, ctx.half_kernels);
  return ActivationPass(activation, ctx.output(), count, ctx.kernels);
}

void ActivationPass::run_tile(void* self, size_t begin, size_t count) {
  auto* p = static_cast<ActivationPass*>(self);
  if (p->half_data_) {
    if (p->activation_ == fb::Activation::SWISH) {
      p->half_kernels_->swish(p->half_data_, p->half_data_, begin, begin + count);
    } else {
      p->half_kernels_->sigmoid(p->half_data_, p->half_data_, begin, begin + count);
    }
  } else if (p->activation_ == fb::Activation::SWISH) {
    p->kernels_->swish(p->data_, p->data_, begin, begin + count);
  } else {
    p->kernels_->sigmoid(p->data_, p->data_, begin, begin + count);
  }
}

void ActivationPass::run(pthreadpool_t pool) { parallel_for(pool, count_, kElementwiseTile, run_tile, this); }

}  // namespace egp

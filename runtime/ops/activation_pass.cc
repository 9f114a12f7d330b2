#include "runtime/ops/activation_pass.h"

namespace egp {

void ActivationPass::run_tile(void* self, size_t begin, size_t count) {
  auto* p = static_cast<ActivationPass*>(self);
  if (p->activation_ == fb::Activation::SWISH) {
    p->kernels_->swish(p->data_, p->data_, begin, begin + count);
  } else {
    p->kernels_->sigmoid(p->data_, p->data_, begin, begin + count);
  }
}

void ActivationPass::run(pthreadpool_t pool) { parallel_for(pool, count_, kElementwiseTile, run_tile, this); }

}  // namespace egp

// Applies a fused activation in place after an op whose kernel cannot fuse it (XNNPACK only
// fuses clamps). Parallel over element tiles.
#pragma once

#include <cstddef>

#include "runtime/ops/prepared_op.h"

namespace egp {

class ActivationPass {
 public:
  ActivationPass() = default;
  ActivationPass(fb::Activation activation, float* data, size_t count, const kernels::KernelTable* kernels)
      : activation_(activation), data_(data), count_(count), kernels_(kernels) {}
  // The same over halves (an fp16 session).
  ActivationPass(fb::Activation activation, uint16_t* data, size_t count, const kernels::HalfKernelTable* kernels)
      : activation_(activation), half_data_(data), count_(count), half_kernels_(kernels) {}
  // The pass for an op's output in either precision.
  static ActivationPass for_output(const OpContext& ctx, fb::Activation activation, size_t count);

  // True when run() has work (sigmoid or swish); relu is fused as a clamp by the producer.
  bool needed() const { return activation_ == fb::Activation::SIGMOID || activation_ == fb::Activation::SWISH; }
  void run(pthreadpool_t pool);

 private:
  static void run_tile(void* self, size_t begin, size_t count);
  fb::Activation activation_ = fb::Activation::NONE;
  float* data_ = nullptr;
  uint16_t* half_data_ = nullptr;  // set instead of data_ in an fp16 session
  size_t count_ = 0;
  const kernels::KernelTable* kernels_ = nullptr;
  const kernels::HalfKernelTable* half_kernels_ = nullptr;
};

// Elements per parallel tile of elementwise work: big enough to amortise dispatch.
inline constexpr size_t kElementwiseTile = 16384;

}  // namespace egp

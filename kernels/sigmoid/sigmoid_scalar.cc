// Portable twin: the same exp approximation as the SIMD twins, one float at a time (the loop is
// branch-free, so the compiler may vectorise it for the baseline ISA).
#include "kernels/internal/math_scalar.h"
#include "kernels/sigmoid/sigmoid.h"

namespace egp::kernels {

void sigmoid_scalar(const float* x, float* y, size_t begin, size_t end) {
  for (size_t i = begin; i < end; ++i) y[i] = internal::sigmoid_scalar_value(x[i]);
}

}  // namespace egp::kernels

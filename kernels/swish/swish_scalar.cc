// Portable twin: the same exp approximation as the SIMD twins, one float at a time.
#include "kernels/internal/math_scalar.h"
#include "kernels/swish/swish.h"

namespace egp::kernels {

void swish_scalar(const float* x, float* y, size_t begin, size_t end) {
  for (size_t i = begin; i < end; ++i) y[i] = internal::swish_scalar_value(x[i]);
}

}  // namespace egp::kernels

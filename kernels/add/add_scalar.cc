#include "kernels/add/add.h"
#include "kernels/internal/math_scalar.h"

namespace egp::kernels {

void add_scalar(const float* a, const float* b, float* y, size_t begin, size_t end, Activation act) {
  if (act == Activation::kSwish) {
    for (size_t i = begin; i < end; ++i) y[i] = internal::swish_scalar_value(a[i] + b[i]);
  } else {
    for (size_t i = begin; i < end; ++i) y[i] = a[i] + b[i];
  }
}

}  // namespace egp::kernels

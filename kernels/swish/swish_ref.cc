// Reference twin: the spec. Plain loop, double precision, std::exp.
#include <cmath>

#include "kernels/swish/swish.h"

namespace egp::kernels {

double swish_reference(double x) {
  if (std::isinf(x)) return x > 0 ? x : -0.0;  // the limit; -inf * sigmoid(-inf) would be NaN
  return x / (1.0 + std::exp(-x));
}

void swish_ref(const float* x, float* y, size_t begin, size_t end) {
  for (size_t i = begin; i < end; ++i) y[i] = static_cast<float>(swish_reference(x[i]));
}

}  // namespace egp::kernels

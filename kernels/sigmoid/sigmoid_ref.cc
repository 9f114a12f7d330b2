// Reference twin: the spec. Plain loop, double precision, std::exp.
#include <cmath>

#include "kernels/sigmoid/sigmoid.h"

namespace egp::kernels {

double sigmoid_reference(double x) { return 1.0 / (1.0 + std::exp(-x)); }

void sigmoid_ref(const float* x, float* y, size_t begin, size_t end) {
  for (size_t i = begin; i < end; ++i) y[i] = static_cast<float>(sigmoid_reference(x[i]));
}

}  // namespace egp::kernels

// Reference twins: the spec. Plain loop, double precision, std::exp.
#include <cmath>

#include "kernels/half.h"
#include "kernels/swish/swish.h"

namespace egp::kernels {
namespace {

template <typename Element>
void swish_loop(const Element* x, Element* y, size_t begin, size_t end) {
  for (size_t i = begin; i < end; ++i) y[i] = from_double<Element>(swish_reference(to_float(x[i])));
}

}  // namespace

double swish_reference(double x) {
  if (std::isinf(x)) return x > 0 ? x : -0.0;  // the limit; -inf * sigmoid(-inf) would be NaN
  return x / (1.0 + std::exp(-x));
}

void swish_ref(const float* x, float* y, size_t begin, size_t end) { swish_loop(x, y, begin, end); }
void swish_ref_f16(const uint16_t* x, uint16_t* y, size_t begin, size_t end) { swish_loop(x, y, begin, end); }

}  // namespace egp::kernels

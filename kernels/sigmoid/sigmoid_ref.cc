// Reference twins: the spec. Plain loop, double precision, std::exp.
#include <cmath>

#include "kernels/half.h"
#include "kernels/sigmoid/sigmoid.h"

namespace egp::kernels {
namespace {

template <typename Element>
void sigmoid_loop(const Element* x, Element* y, size_t begin, size_t end) {
  for (size_t i = begin; i < end; ++i) y[i] = from_double<Element>(sigmoid_reference(to_float(x[i])));
}

}  // namespace

double sigmoid_reference(double x) { return 1.0 / (1.0 + std::exp(-x)); }

void sigmoid_ref(const float* x, float* y, size_t begin, size_t end) { sigmoid_loop(x, y, begin, end); }
void sigmoid_ref_f16(const uint16_t* x, uint16_t* y, size_t begin, size_t end) { sigmoid_loop(x, y, begin, end); }

}  // namespace egp::kernels

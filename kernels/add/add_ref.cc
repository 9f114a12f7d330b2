// Reference twins: the spec. The sum is the IEEE sum in the element type (exactly what every twin
// computes: float, or half for the fp16 twins); swish then runs in double on it and the result is
// rounded once. (Summing in double instead would make the spec depend on the conditioning of
// swish: for x near -8 it amplifies a half-ulp difference in its input about 7 times.)
#include "kernels/add/add.h"
#include "kernels/half.h"
#include "kernels/swish/swish.h"

namespace egp::kernels {
namespace {

template <typename Element>
void add_loop(const Element* a, const Element* b, Element* y, size_t begin, size_t end, Activation act) {
  for (size_t i = begin; i < end; ++i) {
    const Element sum = from_float<Element>(to_float(a[i]) + to_float(b[i]));  // exact in float for halves
    y[i] = act == Activation::kSwish ? from_double<Element>(swish_reference(to_float(sum))) : sum;
  }
}

}  // namespace

void add_ref(const float* a, const float* b, float* y, size_t begin, size_t end, Activation act) {
  add_loop(a, b, y, begin, end, act);
}

void add_ref_f16(const uint16_t* a, const uint16_t* b, uint16_t* y, size_t begin, size_t end, Activation act) {
  add_loop(a, b, y, begin, end, act);
}

}  // namespace egp::kernels

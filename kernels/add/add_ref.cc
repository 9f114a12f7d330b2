// Reference twin: the spec. The sum is the IEEE float sum (exactly what every twin computes);
// swish then runs in double on it and the result is rounded once. (Summing in double instead
// would make the spec depend on the conditioning of swish: for x near -8 it amplifies a
// half-ulp difference in its input about 7 times.)
#include "kernels/add/add.h"
#include "kernels/swish/swish.h"

namespace egp::kernels {

void add_ref(const float* a, const float* b, float* y, size_t begin, size_t end, Activation act) {
  for (size_t i = begin; i < end; ++i) {
    const float sum = a[i] + b[i];
    y[i] = act == Activation::kSwish ? static_cast<float>(swish_reference(sum)) : sum;
  }
}

}  // namespace egp::kernels

#include "kernels/internal/math_avx2.h"
#include "kernels/swish/swish.h"

namespace egp::kernels {

void swish_avx2(const float* x, float* y, size_t begin, size_t end) {
  if (begin < end) internal::swish_array_avx2(x + begin, y + begin, end - begin);
}

}  // namespace egp::kernels

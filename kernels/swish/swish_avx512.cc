#include "kernels/internal/math_avx512.h"
#include "kernels/swish/swish.h"

namespace egp::kernels {

void swish_avx512(const float* x, float* y, size_t begin, size_t end) {
  if (begin < end) internal::swish_array_avx512(x + begin, y + begin, end - begin);
}

}  // namespace egp::kernels

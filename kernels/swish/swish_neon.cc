#include "kernels/internal/math_neon.h"
#include "kernels/swish/swish.h"

namespace egp::kernels {

void swish_neon(const float* x, float* y, size_t begin, size_t end) {
  if (begin < end) internal::swish_array_neon(x + begin, y + begin, end - begin);
}

}  // namespace egp::kernels

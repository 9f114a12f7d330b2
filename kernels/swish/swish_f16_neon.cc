#include "kernels/internal/math_neon_f16.h"
#include "kernels/swish/swish.h"

namespace egp::kernels {

void swish_f16_neon(const uint16_t* x, uint16_t* y, size_t begin, size_t end) {
  if (begin < end) internal::map_f16_neon<internal::swish_f16x8>(x + begin, y + begin, end - begin);
}

}  // namespace egp::kernels

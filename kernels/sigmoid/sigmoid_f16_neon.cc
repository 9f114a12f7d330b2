#include "kernels/internal/math_neon_f16.h"
#include "kernels/sigmoid/sigmoid.h"

namespace egp::kernels {

void sigmoid_f16_neon(const uint16_t* x, uint16_t* y, size_t begin, size_t end) {
  if (begin < end) internal::map_f16_neon<internal::sigmoid_f16x8>(x + begin, y + begin, end - begin);
}

}  // namespace egp::kernels

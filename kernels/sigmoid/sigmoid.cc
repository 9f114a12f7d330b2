// sigmoid over a range, written once over the SIMD vocabulary (simd/logistic.h, or the fp16
// activation in simd/neon_f16.h).
#include "kernels/sigmoid/sigmoid.h"
#include "kernels/simd/simd.h"

namespace egp::kernels {

void EGP_KERNEL(sigmoid)(const simd::Elem* x, simd::Elem* y, size_t begin, size_t end) {
  if (begin < end) simd::map<simd::sigmoid>(x + begin, y + begin, end - begin);
}

}  // namespace egp::kernels

#include "kernels/internal/math_neon.h"
#include "kernels/sigmoid/sigmoid.h"

namespace egp::kernels {

void sigmoid_neon(const float* x, float* y, size_t begin, size_t end) {
  using namespace internal;
  size_t i = begin;
  for (; i + 16 <= end; i += 16) {
    const float32x4_t a = vld1q_f32(x + i);
    const float32x4_t b = vld1q_f32(x + i + 4);
    const float32x4_t c = vld1q_f32(x + i + 8);
    const float32x4_t d = vld1q_f32(x + i + 12);
    vst1q_f32(y + i, sigmoid_f32x4(a));
    vst1q_f32(y + i + 4, sigmoid_f32x4(b));
    vst1q_f32(y + i + 8, sigmoid_f32x4(c));
    vst1q_f32(y + i + 12, sigmoid_f32x4(d));
  }
  for (; i + 4 <= end; i += 4) vst1q_f32(y + i, sigmoid_f32x4(vld1q_f32(x + i)));
  if (i < end) store_partial_neon(y + i, sigmoid_f32x4(load_partial_neon(x + i, end - i)), end - i);
}

}  // namespace egp::kernels

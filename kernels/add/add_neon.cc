#include "kernels/add/add.h"
#include "kernels/internal/math_neon.h"

namespace egp::kernels {
namespace {

template <bool kSwish>
void add_loop(const float* a, const float* b, float* y, size_t begin, size_t end) {
  using namespace internal;
  size_t i = begin;
  for (; i + 8 <= end; i += 8) {
    const float32x4_t s0 = vaddq_f32(vld1q_f32(a + i), vld1q_f32(b + i));
    const float32x4_t s1 = vaddq_f32(vld1q_f32(a + i + 4), vld1q_f32(b + i + 4));
    vst1q_f32(y + i, activate_f32x4(s0, kSwish));
    vst1q_f32(y + i + 4, activate_f32x4(s1, kSwish));
  }
  for (; i + 4 <= end; i += 4) vst1q_f32(y + i, activate_f32x4(vaddq_f32(vld1q_f32(a + i), vld1q_f32(b + i)), kSwish));
  if (i < end) {
    const size_t n = end - i;
    const float32x4_t s = vaddq_f32(load_partial_neon(a + i, n), load_partial_neon(b + i, n));
    store_partial_neon(y + i, activate_f32x4(s, kSwish), n);
  }
}

}  // namespace

void add_neon(const float* a, const float* b, float* y, size_t begin, size_t end, Activation act) {
  if (act == Activation::kSwish) {
    add_loop<true>(a, b, y, begin, end);
  } else {
    add_loop<false>(a, b, y, begin, end);
  }
}

}  // namespace egp::kernels

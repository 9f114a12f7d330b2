// FP16 twin: the half sum on 8 lanes (FADD rounds once, as the ref), swish widened to fp32.
#include "kernels/add/add.h"
#include "kernels/internal/math_neon_f16.h"

namespace egp::kernels {
namespace {

template <bool kSwish>
void add_loop(const uint16_t* a, const uint16_t* b, uint16_t* y, size_t begin, size_t end) {
  using namespace internal;
  size_t i = begin;
  for (; i + 16 <= end; i += 16) {
    const float16x8_t s0 = vaddq_f16(load_f16x8(a + i), load_f16x8(b + i));
    const float16x8_t s1 = vaddq_f16(load_f16x8(a + i + 8), load_f16x8(b + i + 8));
    store_f16x8(y + i, activate_f16x8(s0, kSwish));
    store_f16x8(y + i + 8, activate_f16x8(s1, kSwish));
  }
  for (; i + 8 <= end; i += 8) store_f16x8(y + i, activate_f16x8(vaddq_f16(load_f16x8(a + i), load_f16x8(b + i)), kSwish));
  if (i < end) {
    const size_t n = end - i;
    const float16x8_t s = vaddq_f16(load_partial_f16x8(a + i, n), load_partial_f16x8(b + i, n));
    store_partial_f16x8(y + i, activate_f16x8(s, kSwish), n);
  }
}

}  // namespace

void add_f16_neon(const uint16_t* a, const uint16_t* b, uint16_t* y, size_t begin, size_t end, Activation act) {
  if (act == Activation::kSwish) {
    add_loop<true>(a, b, y, begin, end);
  } else {
    add_loop<false>(a, b, y, begin, end);
  }
}

}  // namespace egp::kernels

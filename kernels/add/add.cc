// y = act(a + b), written once over the SIMD vocabulary (two vectors per step, then one, then a
// partial one). In fp16 the sum is the half sum, as in the ref; swish as in swish.h.
#include "kernels/add/add.h"
#include "kernels/simd/simd.h"

namespace egp::kernels {
namespace {

using namespace simd;

template <bool kSwish>
void add_loop(const Elem* a, const Elem* b, Elem* y, size_t begin, size_t end) {
  size_t i = begin;
  // The one-float build runs swish one value at a time (bench/kernels: 5 % faster than in pairs;
  // the plain sum is 20 % faster in pairs).
  for (; (kWidth > 1 || !kSwish) && i + 2 * kWidth <= end; i += 2 * kWidth) {
    const Vec s0 = add(load(a + i), load(b + i));
    const Vec s1 = add(load(a + i + kWidth), load(b + i + kWidth));
    store(y + i, activate(s0, kSwish));
    store(y + i + kWidth, activate(s1, kSwish));
  }
  for (; i + kWidth <= end; i += kWidth) store(y + i, activate(add(load(a + i), load(b + i)), kSwish));
  if (i < end) {
    const Tail t = tail(end - i);
    store(y + i, activate(add(load(a + i, t), load(b + i, t)), kSwish), t);
  }
}

}  // namespace

void EGP_KERNEL(add)(const Elem* a, const Elem* b, Elem* y, size_t begin, size_t end, Activation act) {
  if (act == Activation::kSwish) {
    add_loop<true>(a, b, y, begin, end);
  } else {
    add_loop<false>(a, b, y, begin, end);
  }
}

}  // namespace egp::kernels

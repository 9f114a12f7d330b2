// Swish / SiLU: y = x * sigmoid(x), elementwise over a range of a flat float buffer.
#pragma once

#include <cstddef>
#include <cstdint>

namespace egp::kernels {

// y[i] = swish(x[i]) for i in [begin, end). In place (x == y) is allowed; otherwise x and y must
// not overlap. Disjoint ranges may run concurrently.
// Special values: NaN -> NaN, +inf -> +inf, -inf -> 0 (either sign), x < -88 -> 0 (either sign).
// Accuracy of the optimized twins vs swish_ref: |err| <= 4e-7 * |ref| + 1e-36 (tests/kernels/swish_test.cc).
using SwishFn = void (*)(const float* x, float* y, size_t begin, size_t end);

void swish_ref(const float* x, float* y, size_t begin, size_t end);

// fp16 storage: y = swish(x) rounded to half. The _ref computes in double from the widened
// halves; _neon_f16 (aarch64 builds, ARMv8.2 FP16 CPUs only) computes in half: within 3 half
// ulps + 2^-20 of the ref for every half (tests/kernels/f16_kernels_test.cc), 0 below -20 (the
// true value rounds to 0 there), NaN -> NaN, +inf -> +inf, -inf -> 0.
using SwishF16Fn = void (*)(const uint16_t* x, uint16_t* y, size_t begin, size_t end);
void swish_ref_f16(const uint16_t* x, uint16_t* y, size_t begin, size_t end);

// The definition every swish in the library is checked against, in double:
// x / (1 + exp(-x)), with swish(+inf) = +inf and swish(-inf) = -0.
double swish_reference(double x);

}  // namespace egp::kernels

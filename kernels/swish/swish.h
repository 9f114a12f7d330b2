// Swish / SiLU: y = x * sigmoid(x), elementwise over a range of a flat float buffer.
#pragma once

#include <cstddef>

namespace egp::kernels {

// y[i] = swish(x[i]) for i in [begin, end). In place (x == y) is allowed; otherwise x and y must
// not overlap. Disjoint ranges may run concurrently.
// Special values: NaN -> NaN, +inf -> +inf, -inf -> 0 (either sign), x < -88 -> 0 (either sign).
// Accuracy of the optimized twins vs swish_ref: |err| <= 4e-7 * |ref| + 1e-36 (tests/kernels/swish_test.cc).
using SwishFn = void (*)(const float* x, float* y, size_t begin, size_t end);

void swish_ref(const float* x, float* y, size_t begin, size_t end);
void swish_scalar(const float* x, float* y, size_t begin, size_t end);
void swish_avx2(const float* x, float* y, size_t begin, size_t end);    // x86-64 builds only
void swish_avx512(const float* x, float* y, size_t begin, size_t end);  // x86-64 builds only
void swish_neon(const float* x, float* y, size_t begin, size_t end);    // aarch64 builds only

// The definition every swish in the library is checked against, in double:
// x / (1 + exp(-x)), with swish(+inf) = +inf and swish(-inf) = -0.
double swish_reference(double x);

}  // namespace egp::kernels

// Logistic sigmoid: y = 1 / (1 + exp(-x)), elementwise over a range of a flat float buffer.
#pragma once

#include <cstddef>
#include <cstdint>

namespace egp::kernels {

// y[i] = sigmoid(x[i]) for i in [begin, end). In place (x == y) is allowed; otherwise x and y must
// not overlap. Disjoint ranges may run concurrently.
// Special values: NaN -> NaN, +inf -> 1, -inf -> 0, x < -88 -> 0.
// Accuracy of the optimized twins vs sigmoid_ref: |err| <= 4e-7 * |ref| + 1e-37 (tests/kernels/sigmoid_test.cc).
using SigmoidFn = void (*)(const float* x, float* y, size_t begin, size_t end);

void sigmoid_ref(const float* x, float* y, size_t begin, size_t end);

// fp16 storage, as swish.h's fp16 twins.
using SigmoidF16Fn = void (*)(const uint16_t* x, uint16_t* y, size_t begin, size_t end);
void sigmoid_ref_f16(const uint16_t* x, uint16_t* y, size_t begin, size_t end);

// The definition, in double: 1 / (1 + exp(-x)).
double sigmoid_reference(double x);

}  // namespace egp::kernels

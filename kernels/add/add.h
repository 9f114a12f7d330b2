// Elementwise add with an optional fused activation: y = act(a + b).
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernels/activation.h"

namespace egp::kernels {

// y[i] = act(a[i] + b[i]) for i in [begin, end). y may equal a or b (in place); otherwise the
// buffers must not overlap. Disjoint ranges may run concurrently. NaN propagates.
// Accuracy vs add_ref: exact for kNone; swish as in swish.h.
using AddFn = void (*)(const float* a, const float* b, float* y, size_t begin, size_t end, Activation act);

void add_ref(const float* a, const float* b, float* y, size_t begin, size_t end, Activation act);

// fp16 storage: the sum is the half sum (one rounding, what FP16 arithmetic gives), then swish
// in double (ref) or in half (_neon_f16, ARMv8.2 FP16; as swish.h), rounded to half.
using AddF16Fn = void (*)(const uint16_t* a, const uint16_t* b, uint16_t* y, size_t begin, size_t end, Activation act);
void add_ref_f16(const uint16_t* a, const uint16_t* b, uint16_t* y, size_t begin, size_t end, Activation act);

}  // namespace egp::kernels

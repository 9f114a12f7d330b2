// The activations a kernel can fuse into its store. The network only ever fuses swish
// (SiLU, x * sigmoid(x)); kNone exists for the plain sums.
#pragma once

namespace egp::kernels {

enum class Activation { kNone, kSwish };

}  // namespace egp::kernels

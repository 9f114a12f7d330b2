// One table of function pointers per ISA for every hand-written kernel, and the run-time choice
// of the table the runtime uses.
#pragma once

#include "kernels/add/add.h"
#include "kernels/channel_scale/channel_scale.h"
#include "kernels/global_average_pool/global_average_pool.h"
#include "kernels/isa.h"
#include "kernels/maxpool2d_zero/maxpool2d_zero.h"
#include "kernels/sigmoid/sigmoid.h"
#include "kernels/strided_copy/strided_copy.h"
#include "kernels/swish/swish.h"
#include "kernels/upsample2x_nearest/upsample2x_nearest.h"
#include "kernels/weighted_sum/weighted_sum.h"

namespace egp::kernels {

struct KernelTable {
  Isa isa;           // kScalar for the reference table
  const char* name;  // "ref", "scalar", "avx2", "avx512", "neon"
  SwishFn swish;
  SigmoidFn sigmoid;
  AddFn add;
  ChannelScaleFn channel_scale;
  GlobalAveragePoolFn global_average_pool;
  MaxPool2dZeroFn maxpool2d_zero;
  Upsample2xNearestFn upsample2x_nearest;
  WeightedSumFn weighted_sum;
  StridedCopyFn strided_copy;
};

// The fp16 twins (IEEE half storage, uint16_t): the kernels an fp16 session runs.
struct HalfKernelTable {
  const char* name;  // "ref" (fp32/double arithmetic on half storage, any CPU) or "neon_f16"
  SwishF16Fn swish;
  SigmoidF16Fn sigmoid;
  AddF16Fn add;
  ChannelScaleF16Fn channel_scale;
  GlobalAveragePoolF16Fn global_average_pool;
  MaxPool2dZeroF16Fn maxpool2d_zero;
  Upsample2xNearestF16Fn upsample2x_nearest;
  WeightedSumF16Fn weighted_sum;
  StridedCopyF16Fn strided_copy;
};

// The *_f16_ref twins.
const HalfKernelTable& half_reference_kernel_table();
// The ARMv8.2 FP16 NEON twins where fp16_arithmetic_available(), else the references.
const HalfKernelTable& best_half_kernel_table();

// The table for `isa` if isa_available(isa); otherwise the scalar table (check `.isa`), so the
// result is always safe to call.
const KernelTable& kernel_table(Isa isa);

// The *_ref twins (slow; the spec for tests and benchmarks).
const KernelTable& reference_kernel_table();

// The table the runtime uses: kernel_table(detect_best_isa()), unless the environment variable
// EGP_FORCE_ISA=scalar|avx2|avx512|neon names another available ISA (an unknown or unavailable
// name is ignored). Chosen once, on first call; thread-safe.
const KernelTable& best_kernel_table();

}  // namespace egp::kernels

#include "kernels/kernel_table.h"

#include <cstdlib>

namespace egp::kernels {
namespace {

// copy_suffix: strided_copy is memory-bound, so every ISA table shares the scalar twin.
#define EGP_KERNEL_TABLE(isa_value, name_string, suffix, copy_suffix)                                          \
  KernelTable {                                                                                                \
    isa_value, name_string, swish_##suffix, sigmoid_##suffix, add_##suffix, channel_scale_##suffix,            \
        global_avg_pool_##suffix, maxpool2d_zero_##suffix, upsample2x_nearest_##suffix, weighted_sum_##suffix, \
        strided_copy_##copy_suffix                                                                             \
  }

constexpr KernelTable kRefTable = EGP_KERNEL_TABLE(Isa::kScalar, "ref", ref, ref);
constexpr KernelTable kScalarTable = EGP_KERNEL_TABLE(Isa::kScalar, "scalar", scalar, scalar);
#if EGP_KERNELS_X86
constexpr KernelTable kAvx2Table = EGP_KERNEL_TABLE(Isa::kAvx2, "avx2", avx2, scalar);
constexpr KernelTable kAvx512Table = EGP_KERNEL_TABLE(Isa::kAvx512, "avx512", avx512, scalar);
#endif
#if EGP_KERNELS_NEON
constexpr KernelTable kNeonTable = EGP_KERNEL_TABLE(Isa::kNeon, "neon", neon, scalar);
#endif

#undef EGP_KERNEL_TABLE

// copy_suffix as above: the NEON FP16 table copies halves with the portable twin.
#define EGP_HALF_KERNEL_TABLE(name_string, suffix, copy_suffix)                                                \
  HalfKernelTable {                                                                                            \
    name_string, swish_##suffix, sigmoid_##suffix, add_##suffix, channel_scale_##suffix,                       \
        global_avg_pool_##suffix, maxpool2d_zero_##suffix, upsample2x_nearest_##suffix, weighted_sum_##suffix, \
        strided_copy_##copy_suffix                                                                             \
  }

constexpr HalfKernelTable kHalfRefTable = EGP_HALF_KERNEL_TABLE("ref", f16_ref, f16_ref);
#if EGP_KERNELS_NEON
constexpr HalfKernelTable kHalfNeonTable = EGP_HALF_KERNEL_TABLE("neon_f16", f16_neon, f16_scalar);
#endif

#undef EGP_HALF_KERNEL_TABLE

}  // namespace

const KernelTable& kernel_table(Isa isa) {
  if (!isa_available(isa)) return kScalarTable;
  switch (isa) {
    case Isa::kScalar:
      return kScalarTable;
#if EGP_KERNELS_X86
    case Isa::kAvx2:
      return kAvx2Table;
    case Isa::kAvx512:
      return kAvx512Table;
#endif
#if EGP_KERNELS_NEON
    case Isa::kNeon:
      return kNeonTable;
#endif
    default:
      return kScalarTable;
  }
}

const KernelTable& reference_kernel_table() { return kRefTable; }

const HalfKernelTable& half_reference_kernel_table() { return kHalfRefTable; }

const HalfKernelTable& best_half_kernel_table() {
#if EGP_KERNELS_NEON
  // EGP_FORCE_ISA=scalar also picks the references here (fp32 arithmetic on fp16 storage): it
  // separates our kernels' share of an fp16 session's error from XNNPACK's.
  Isa forced;
  const bool scalar_forced = parse_isa(std::getenv("EGP_FORCE_ISA"), &forced) && forced == Isa::kScalar;
  if (fp16_arithmetic_available() && !scalar_forced) return kHalfNeonTable;
#endif
  return kHalfRefTable;
}

const KernelTable& best_kernel_table() {
  static const KernelTable& table = []() -> const KernelTable& {
    Isa isa = detect_best_isa();
    Isa forced;
    if (parse_isa(std::getenv("EGP_FORCE_ISA"), &forced) && isa_available(forced)) isa = forced;
    return kernel_table(isa);
  }();
  return table;
}

}  // namespace egp::kernels

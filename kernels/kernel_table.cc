#include "kernels/kernel_table.h"

#include <cstdlib>
#include <type_traits>

#include "kernels/kernel_list.h"  // generated: EGP_KERNEL_OPS, EGP_{FLOAT,HALF}_KERNEL_ISAS

namespace egp::kernels {

// The per-ISA builds of every op (<op>/<op>.cc, one object per ISA), declared from the table's
// own field types so a signature can only be written once.
#define EGP_DECLARE_FLOAT_KERNEL(op, isa) std::remove_pointer_t<decltype(KernelTable::op)> op##_##isa;
#define EGP_DECLARE_HALF_KERNEL(op, isa) std::remove_pointer_t<decltype(HalfKernelTable::op)> op##_##isa;
#define EGP_DECLARE_FLOAT_ISA(isa, enumerator) EGP_KERNEL_OPS(EGP_DECLARE_FLOAT_KERNEL, isa)
#define EGP_DECLARE_HALF_ISA(isa, enumerator) EGP_KERNEL_OPS(EGP_DECLARE_HALF_KERNEL, isa)
EGP_FLOAT_KERNEL_ISAS(EGP_DECLARE_FLOAT_ISA)
EGP_HALF_KERNEL_ISAS(EGP_DECLARE_HALF_ISA)

namespace {

#define EGP_SET_KERNEL(op, suffix) table.op = op##_##suffix;

constexpr KernelTable kRefTable = [] {
  KernelTable table{Isa::kScalar, "ref"};
  EGP_KERNEL_OPS(EGP_SET_KERNEL, ref)
  return table;
}();

constexpr HalfKernelTable kHalfRefTable = [] {
  HalfKernelTable table{"ref"};
  EGP_KERNEL_OPS(EGP_SET_KERNEL, ref_f16)
  return table;
}();

#define EGP_FLOAT_TABLE(isa, enumerator)      \
  [] {                                        \
    KernelTable table{Isa::enumerator, #isa}; \
    EGP_KERNEL_OPS(EGP_SET_KERNEL, isa)       \
    return table;                             \
  }(),
constexpr KernelTable kFloatTables[] = {EGP_FLOAT_KERNEL_ISAS(EGP_FLOAT_TABLE)};

#define EGP_HALF_TABLE(isa, enumerator)                  \
  constexpr HalfKernelTable kHalfTable_##isa = [] { \
    HalfKernelTable table{#isa};                    \
    EGP_KERNEL_OPS(EGP_SET_KERNEL, isa)             \
    return table;                                   \
  }();
EGP_HALF_KERNEL_ISAS(EGP_HALF_TABLE)
#define EGP_HALF_TABLE_ADDRESS(isa, enumerator) &kHalfTable_##isa,
// The fp16 builds, null-terminated (only aarch64 has one: it needs FP16 arithmetic, the
// condition for every fp16 kernel).
constexpr const HalfKernelTable* kHalfBuilds[] = {EGP_HALF_KERNEL_ISAS(EGP_HALF_TABLE_ADDRESS) nullptr};

const KernelTable& scalar_table() { return kFloatTables[0]; }  // scalar is first in every build

}  // namespace

const KernelTable& kernel_table(Isa isa) {
  if (!isa_available(isa)) return scalar_table();
  for (const KernelTable& table : kFloatTables) {
    if (table.isa == isa) return table;
  }
  return scalar_table();
}

const KernelTable& reference_kernel_table() { return kRefTable; }

const HalfKernelTable& half_reference_kernel_table() { return kHalfRefTable; }

const HalfKernelTable& best_half_kernel_table() {
  // EGP_FORCE_ISA=scalar also picks the references here (fp32 arithmetic on fp16 storage): it
  // separates our kernels' share of an fp16 session's error from XNNPACK's.
  Isa forced;
  const bool scalar_forced = parse_isa(std::getenv("EGP_FORCE_ISA"), &forced) && forced == Isa::kScalar;
  if (kHalfBuilds[0] != nullptr && fp16_arithmetic_available() && !scalar_forced) return *kHalfBuilds[0];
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

#include "kernels/isa.h"

#include <cpuinfo.h>

#include <cstring>

namespace egp::kernels {
#if EGP_KERNELS_X86 || EGP_KERNELS_NEON
namespace {

bool cpuinfo_ready() {
  // cpuinfo_initialize() runs its probe once (pthread_once) and is safe to call repeatedly.
  static const bool ready = cpuinfo_initialize();
  return ready;
}

}  // namespace
#endif

bool isa_available(Isa isa) {
  switch (isa) {
    case Isa::kScalar:
      return true;
    case Isa::kAvx2:
#if EGP_KERNELS_X86
      return cpuinfo_ready() && cpuinfo_has_x86_avx2() && cpuinfo_has_x86_fma3();
#else
      return false;
#endif
    case Isa::kAvx512:
#if EGP_KERNELS_X86
      // The AVX-512 files also use AVX2/FMA instructions; every AVX-512F CPU has them.
      return cpuinfo_ready() && cpuinfo_has_x86_avx512f() && cpuinfo_has_x86_avx2() && cpuinfo_has_x86_fma3();
#else
      return false;
#endif
    case Isa::kNeon:
#if EGP_KERNELS_NEON
      return true;  // Advanced SIMD is part of the aarch64 baseline.
#else
      return false;
#endif
  }
  return false;
}

bool fp16_arithmetic_available() {
#if EGP_KERNELS_NEON
  // The same probe XNNPACK's f16 operators dispatch on (they refuse to run without it).
  return cpuinfo_ready() && cpuinfo_has_arm_neon_fp16_arith();
#else
  return false;
#endif
}

Isa detect_best_isa() {
  if (isa_available(Isa::kAvx512)) return Isa::kAvx512;
  if (isa_available(Isa::kAvx2)) return Isa::kAvx2;
  if (isa_available(Isa::kNeon)) return Isa::kNeon;
  return Isa::kScalar;
}

const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::kScalar:
      return "scalar";
    case Isa::kAvx2:
      return "avx2";
    case Isa::kAvx512:
      return "avx512";
    case Isa::kNeon:
      return "neon";
  }
  return "unknown";
}

bool parse_isa(const char* name, Isa* isa_out) {
  if (name == nullptr) return false;
  for (Isa isa : kAllIsas) {
    if (std::strcmp(name, isa_name(isa)) == 0) {
      *isa_out = isa;
      return true;
    }
  }
  return false;
}

}  // namespace egp::kernels

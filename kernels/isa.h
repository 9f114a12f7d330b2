// Instruction-set selection for the hand-written kernels. Every op has a scalar build; the
// x86-64 build adds AVX2+FMA and AVX-512F builds, the aarch64 build NEON and NEON FP16 ones
// (kernels/CMakeLists.txt). Which ones may run is decided at run time from cpuinfo.
#pragma once

namespace egp::kernels {

enum class Isa { kScalar, kAvx2, kAvx512, kNeon };

inline constexpr Isa kAllIsas[] = {Isa::kScalar, Isa::kAvx2, Isa::kAvx512, Isa::kNeon};

// True if this build contains kernels for `isa` and the CPU (and OS) can run them. kScalar is
// always available. Thread-safe.
bool isa_available(Isa isa);

// True on an aarch64 CPU with the ARMv8.2 FP16 arithmetic instructions (FEAT_FP16: Cortex-A55,
// A75, A76...), the condition for the fp16 kernels and XNNPACK's f16 operators. Thread-safe.
bool fp16_arithmetic_available();

// The fastest available ISA: kAvx512 > kAvx2 > kScalar on x86-64, kNeon on aarch64.
Isa detect_best_isa();

// "scalar", "avx2", "avx512", "neon".
const char* isa_name(Isa isa);

// Parses the names isa_name() returns (case-sensitive). Returns false for anything else.
bool parse_isa(const char* name, Isa* isa_out);

}  // namespace egp::kernels

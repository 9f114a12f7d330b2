// egopose_version(): one line for an app's log that says which build runs and which code paths
// it picked on this CPU (the hand-written kernels' ISA and the CPU features XNNPACK dispatches on).
#include <cpuinfo.h>

#include <string>

#include "kernels/kernel_table.h"
#include "platform/egopose.h"

#ifndef EGP_VERSION_STRING
#define EGP_VERSION_STRING "unknown"
#endif
#ifndef EGP_GIT_HASH
#define EGP_GIT_HASH "unknown"
#endif
#ifndef EGP_XNNPACK_BUILD
#define EGP_XNNPACK_BUILD "unknown"
#endif

namespace {

std::string xnnpack_features() {
  if (!cpuinfo_initialize()) return "cpuinfo failed";
  std::string s;
  auto add = [&s](bool has, const char* name) {
    if (has) s += s.empty() ? name : std::string(" ") + name;
  };
#if defined(__x86_64__) || defined(_M_X64)
  add(cpuinfo_has_x86_avx512f(), "avx512f");
  add(cpuinfo_has_x86_avx2(), "avx2");
  add(cpuinfo_has_x86_fma3(), "fma3");
  add(cpuinfo_has_x86_f16c(), "f16c");
  add(cpuinfo_has_x86_sse4_1(), "sse4.1");
#elif defined(__aarch64__) || defined(_M_ARM64)
  add(cpuinfo_has_arm_neon(), "neon");
  add(cpuinfo_has_arm_neon_fp16_arith(), "fp16arith");
  add(cpuinfo_has_arm_neon_dot(), "dot");
#endif
  return s.empty() ? "none" : s;
}

}  // namespace

extern "C" const char* egopose_version(void) {
  // Built once (thread-safe static initialization); the pointer stays valid.
  static const std::string text = std::string("egopose ") + EGP_VERSION_STRING + " (git " + EGP_GIT_HASH +
                                  "); kernels " + egp::kernels::best_kernel_table().name + "; " + EGP_XNNPACK_BUILD +
                                  "; cpu " + xnnpack_features();
  return text.c_str();
}

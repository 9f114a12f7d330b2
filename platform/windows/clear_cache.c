/* __clear_cache for Windows on ARM64. XNNPACK's code-memory helpers (src/jit/memory.c) are
 * compiled even with its JIT off and call the compiler-rt builtin, which Zig 0.11's compiler-rt
 * for aarch64-windows lacks, so egopose.dll would not link. This is what the builtin does on
 * Windows: make freshly written code visible to instruction fetch. */
#include <windows.h>

void __clear_cache(void* begin, void* end) {
  FlushInstructionCache(GetCurrentProcess(), begin, (SIZE_T)((char*)end - (char*)begin));
}

// Process-wide XNNPACK initialisation with a counting allocator, so the runtime can report how
// many bytes XNNPACK holds (packed weights) and tests can prove that run() allocates nothing.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/status.h"

namespace egp {

// Idempotent and thread-safe; fails on CPUs XNNPACK does not support.
Status ensure_xnnpack_initialized();

struct XnnpackMemoryStats {
  size_t live_bytes = 0;       // currently allocated by XNNPACK
  uint64_t allocations = 0;    // allocate/reallocate calls since start
};
XnnpackMemoryStats xnnpack_memory_stats();

}  // namespace egp

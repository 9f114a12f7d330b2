// Large, page-backed blocks for the arena and XNNPACK's packed weights. Where the OS has
// transparent huge pages the blocks ask for them: on the VMs this project is measured on a 4 KiB
// page fault costs ~16 us, so 30 MB of fresh memory would cost ~120 ms of faults at 4 KiB
// pages and ~3 ms at 2 MiB pages.
#pragma once

#include <cstddef>

namespace egp {

inline constexpr size_t kHugePageBytes = size_t{2} << 20;

// Zero-filled, 64-byte (at least) aligned block of `bytes`; nullptr when out of memory.
// `populate` faults every page in now (prepare) rather than on first use (run).
void* allocate_pages(size_t bytes, bool populate);
void free_pages(void* block, size_t bytes);

}  // namespace egp

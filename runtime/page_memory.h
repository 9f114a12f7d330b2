// Large, page-backed blocks for the arena and XNNPACK's packed weights. Where the OS has
// transparent huge pages the blocks ask for them: on the VMs this project is measured on a 4 KiB
// page fault costs ~16 us, so 30 MB of fresh memory would cost ~120 ms of faults at 4 KiB
// pages and ~3 ms at 2 MiB pages. On Windows the blocks come from VirtualAlloc (large pages only
// where the process holds the privilege, never in a UWP app), and the aligned heap helpers map
// to _aligned_malloc, because the MSVC and mingw CRTs have no std::aligned_alloc.
#pragma once

#include <cstddef>

namespace egp {

inline constexpr size_t kHugePageBytes = size_t{2} << 20;

// Zero-filled, 64-byte (at least) aligned block of `bytes`; nullptr when out of memory.
// `populate` faults every page in now (prepare) rather than on first use (run).
void* allocate_pages(size_t bytes, bool populate);
void free_pages(void* block, size_t bytes);

// A heap block of `bytes` aligned to `alignment` (a power of two); free it with free_aligned.
void* allocate_aligned(size_t alignment, size_t bytes);
void free_aligned(void* block);

// The OS page size in bytes.
size_t os_page_size();

}  // namespace egp

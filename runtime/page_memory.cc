#include "runtime/page_memory.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>

#if defined(_WIN32)
#include <malloc.h>
#include <windows.h>
#elif defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#else
#include <unistd.h>
#endif

namespace egp {
namespace {

[[maybe_unused]] size_t rounded(size_t bytes, size_t unit) { return (bytes + unit - 1) / unit * unit; }

}  // namespace

#if defined(_WIN32)
void* allocate_aligned(size_t alignment, size_t bytes) { return _aligned_malloc(bytes ? bytes : 1, alignment); }
void free_aligned(void* block) { _aligned_free(block); }

size_t os_page_size() {
  SYSTEM_INFO info;
  GetSystemInfo(&info);
  return info.dwPageSize;
}
#else
void* allocate_aligned(size_t alignment, size_t bytes) {
  return std::aligned_alloc(alignment, rounded(bytes ? bytes : 1, alignment));
}
void free_aligned(void* block) { std::free(block); }

size_t os_page_size() { return static_cast<size_t>(sysconf(_SC_PAGESIZE)); }
#endif

#if defined(__linux__)
void* allocate_pages(size_t bytes, bool populate) {
  if (bytes == 0) bytes = 1;
  // Over-map by one huge page so the block can start on a huge-page boundary.
  const size_t size = rounded(bytes, kHugePageBytes);
  void* raw = mmap(nullptr, size + kHugePageBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  const uintptr_t start = reinterpret_cast<uintptr_t>(raw);
  const uintptr_t aligned = (start + kHugePageBytes - 1) & ~(uintptr_t(kHugePageBytes) - 1);
  if (aligned > start) munmap(raw, aligned - start);
  const uintptr_t end = aligned + size;
  const uintptr_t raw_end = start + size + kHugePageBytes;
  if (raw_end > end) munmap(reinterpret_cast<void*>(end), raw_end - end);
  void* block = reinterpret_cast<void*>(aligned);
  madvise(block, size, MADV_HUGEPAGE);  // advisory: fine if THP is off
#ifdef MADV_POPULATE_WRITE
  if (populate) madvise(block, size, MADV_POPULATE_WRITE);
#else
  if (populate) std::memset(block, 0, size);
#endif
  return block;
}

void free_pages(void* block, size_t bytes) {
  if (block) munmap(block, rounded(bytes ? bytes : 1, kHugePageBytes));
}
#elif defined(_WIN32)
namespace {

void* virtual_alloc(size_t bytes, DWORD flags) {
#if defined(WINAPI_FAMILY) && WINAPI_FAMILY == WINAPI_FAMILY_APP
  return VirtualAllocFromApp(nullptr, bytes, flags, PAGE_READWRITE);
#else
  return VirtualAlloc(nullptr, bytes, flags, PAGE_READWRITE);
#endif
}

}  // namespace

void* allocate_pages(size_t bytes, bool populate) {
  if (bytes == 0) bytes = 1;
  // Committed pages read as zero. Large pages need SeLockMemoryPrivilege, which a desktop
  // process may hold and an app container never does: try them for big blocks, fall back.
  void* block = nullptr;
#if !(defined(WINAPI_FAMILY) && WINAPI_FAMILY == WINAPI_FAMILY_APP)
  const size_t large = GetLargePageMinimum();
  if (large && bytes >= large) block = virtual_alloc(rounded(bytes, large), MEM_RESERVE | MEM_COMMIT | MEM_LARGE_PAGES);
#endif
  if (!block) block = virtual_alloc(bytes, MEM_RESERVE | MEM_COMMIT);
  if (block && populate) {
    const size_t page = os_page_size();
    volatile unsigned char* p = static_cast<unsigned char*>(block);
    for (size_t offset = 0; offset < bytes; offset += page) p[offset] = 0;  // fault each page in now
  }
  return block;
}

void free_pages(void* block, size_t) {
  if (block) VirtualFree(block, 0, MEM_RELEASE);
}
#else
void* allocate_pages(size_t bytes, bool /*populate*/) {
  void* block = allocate_aligned(64, rounded(bytes ? bytes : 1, 64));
  if (block) std::memset(block, 0, bytes);  // touching it is also what populate asks for
  return block;
}

void free_pages(void* block, size_t) { free_aligned(block); }
#endif

}  // namespace egp

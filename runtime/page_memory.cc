#include "runtime/page_memory.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace egp {
namespace {

size_t rounded(size_t bytes) { return (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes; }

}  // namespace

#if defined(__linux__)
void* allocate_pages(size_t bytes, bool populate) {
  if (bytes == 0) bytes = 1;
  // Over-map by one huge page so the block can start on a huge-page boundary.
  const size_t size = rounded(bytes);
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
  if (block) munmap(block, rounded(bytes ? bytes : 1));
}
#else
void* allocate_pages(size_t bytes, bool /*populate*/) {
  void* block = std::aligned_alloc(64, (bytes + 63) / 64 * 64 + 64);
  if (block) std::memset(block, 0, bytes);  // touching it is also what populate asks for
  return block;
}

void free_pages(void* block, size_t) { std::free(block); }
#endif

}  // namespace egp

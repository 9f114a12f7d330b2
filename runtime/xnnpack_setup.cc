#include "runtime/xnnpack_setup.h"

#include <xnnpack.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace egp {
namespace {

std::atomic<size_t> g_live_bytes{0};
std::atomic<uint64_t> g_allocations{0};

// Every block carries a header in front of the user pointer: the pointer malloc returned and
// the size, so free can find both. 64 bytes keeps the user pointer 64-byte aligned.
constexpr size_t kHeader = 64;
struct BlockHeader {
  void* raw;
  size_t size;
};

void* counted_aligned_alloc(size_t alignment, size_t size) {
  if (alignment < kHeader) alignment = kHeader;
  void* raw = std::malloc(size + alignment + kHeader);
  if (!raw) return nullptr;
  uintptr_t user = (reinterpret_cast<uintptr_t>(raw) + kHeader + alignment - 1) & ~(uintptr_t(alignment) - 1);
  BlockHeader h{raw, size};
  std::memcpy(reinterpret_cast<void*>(user - sizeof(BlockHeader)), &h, sizeof(h));
  g_live_bytes += size;
  ++g_allocations;
  return reinterpret_cast<void*>(user);
}

BlockHeader header_of(void* p) {
  BlockHeader h;
  std::memcpy(&h, static_cast<char*>(p) - sizeof(BlockHeader), sizeof(h));
  return h;
}

void counted_free(void*, void* p) {
  if (!p) return;
  BlockHeader h = header_of(p);
  g_live_bytes -= h.size;
  std::free(h.raw);
}

void* counted_allocate(void*, size_t size) { return counted_aligned_alloc(kHeader, size); }
void* counted_aligned_allocate(void*, size_t alignment, size_t size) { return counted_aligned_alloc(alignment, size); }

void* counted_reallocate(void* ctx, void* p, size_t size) {
  if (!p) return counted_allocate(ctx, size);
  const BlockHeader h = header_of(p);
  void* q = counted_allocate(ctx, size);
  if (!q) return nullptr;
  std::memcpy(q, p, h.size < size ? h.size : size);
  counted_free(ctx, p);
  return q;
}

const xnn_allocator kCountingAllocator = {nullptr, counted_allocate, counted_reallocate, counted_free,
                                          counted_aligned_allocate, counted_free};

}  // namespace

Status ensure_xnnpack_initialized() {
  static std::once_flag once;
  static xnn_status status = xnn_status_uninitialized;
  std::call_once(once, [] { status = xnn_initialize(&kCountingAllocator); });
  if (status == xnn_status_unsupported_hardware) return unsupported("XNNPACK does not support this CPU");
  if (status != xnn_status_success) return internal_error("xnn_initialize failed with status " + std::to_string(status));
  return Status();
}

XnnpackMemoryStats xnnpack_memory_stats() { return {g_live_bytes.load(), g_allocations.load()}; }

}  // namespace egp

#include "runtime/xnnpack_setup.h"

#include <xnnpack.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "runtime/page_memory.h"

namespace egp {
namespace {

std::atomic<size_t> g_live_bytes{0};
std::atomic<uint64_t> g_allocations{0};

// XNNPACK allocates its packed weights and indirection buffers in hundreds of blocks at prepare.
// They are carved out of huge-page-backed chunks (see page_memory.h for why), bump-allocated; a
// chunk is returned to the OS when its last block is freed.
constexpr size_t kChunkBytes = size_t{4} << 20;
constexpr size_t kHeader = 64;  // keeps user pointers 64-byte aligned

struct Chunk {
  char* base;
  size_t size;
  size_t used;
  size_t live;  // blocks not yet freed
};

struct BlockHeader {
  Chunk* chunk;
  size_t size;
};

std::mutex g_mutex;
Chunk* g_current = nullptr;  // the chunk new small blocks come from

Chunk* new_chunk(size_t bytes) {
  void* base = allocate_pages(bytes, /*populate=*/false);
  if (!base) return nullptr;
  auto* c = static_cast<Chunk*>(std::malloc(sizeof(Chunk)));
  if (!c) {
    free_pages(base, bytes);
    return nullptr;
  }
  *c = Chunk{static_cast<char*>(base), bytes, 0, 0};
  return c;
}

void release_chunk(Chunk* c) {
  free_pages(c->base, c->size);
  std::free(c);
}

void* counted_aligned_alloc(size_t alignment, size_t size) {
  if (alignment < kHeader) alignment = kHeader;
  const size_t need = size + kHeader + alignment;
  std::lock_guard<std::mutex> lock(g_mutex);
  Chunk* c = nullptr;
  if (need > kChunkBytes / 2) {
    c = new_chunk(need);  // a big block gets a chunk of its own
  } else {
    if (!g_current || g_current->used + need > g_current->size) {
      if (g_current && g_current->live == 0) release_chunk(g_current);
      g_current = new_chunk(kChunkBytes);
    }
    c = g_current;
  }
  if (!c) return nullptr;
  const uintptr_t start = reinterpret_cast<uintptr_t>(c->base) + c->used + kHeader;
  const uintptr_t user = (start + alignment - 1) & ~(uintptr_t(alignment) - 1);
  c->used = user + size - reinterpret_cast<uintptr_t>(c->base);
  ++c->live;
  const BlockHeader h{c, size};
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
  const BlockHeader h = header_of(p);
  g_live_bytes -= h.size;
  std::lock_guard<std::mutex> lock(g_mutex);
  if (--h.chunk->live == 0 && h.chunk != g_current) release_chunk(h.chunk);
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

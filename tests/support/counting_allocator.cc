#include "tests/support/counting_allocator.h"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(_WIN32)
#include <malloc.h>
#endif

namespace {
std::atomic<uint64_t> g_news{0};
thread_local uint64_t t_news = 0;
}  // namespace

// Every form of the global allocation functions is replaced, so that whatever allocates is
// counted and whatever frees matches (also under AddressSanitizer).
namespace {
void* counted_alloc(size_t n, size_t align) {
  ++g_news;
  ++t_news;
  if (align <= alignof(std::max_align_t)) return std::malloc(n ? n : 1);
#if defined(_WIN32)
  return _aligned_malloc(n ? n : 1, align);  // the Windows CRTs have no aligned_alloc
#else
  return std::aligned_alloc(align, (n + align - 1) / align * align);
#endif
}
// What the aligned forms of delete call: the free that matches counted_alloc's choice.
void aligned_free(void* p, std::align_val_t a) {
#if defined(_WIN32)
  if (static_cast<size_t>(a) > alignof(std::max_align_t)) return _aligned_free(p);
#endif
  (void)a;
  std::free(p);
}
}  // namespace

void* operator new(size_t n) {
  if (void* p = counted_alloc(n, 0)) return p;
  throw std::bad_alloc();
}
void* operator new[](size_t n) { return operator new(n); }
void* operator new(size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n, 0); }
void* operator new[](size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n, 0); }
void* operator new(size_t n, std::align_val_t a) {
  if (void* p = counted_alloc(n, static_cast<size_t>(a))) return p;
  throw std::bad_alloc();
}
void* operator new[](size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t a) noexcept { aligned_free(p, a); }
void operator delete[](void* p, std::align_val_t a) noexcept { aligned_free(p, a); }
void operator delete(void* p, size_t, std::align_val_t a) noexcept { aligned_free(p, a); }
void operator delete[](void* p, size_t, std::align_val_t a) noexcept { aligned_free(p, a); }

namespace egp::test {

uint64_t allocation_count() { return g_news.load(); }
uint64_t thread_allocation_count() { return t_news; }

}  // namespace egp::test

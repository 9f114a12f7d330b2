// Shared helpers for the kernel tests: guard-page buffers, the loop over available ISAs, and a
// tolerance check that reports the first mismatches with their index.
#pragma once

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#include <sys/mman.h>
#include <unistd.h>
#define EGP_TEST_HAVE_MMAP 1
#elif defined(_WIN32)
#include <windows.h>
#define EGP_TEST_HAVE_MMAP 1  // VirtualAlloc + VirtualProtect play mmap + mprotect
#else
#define EGP_TEST_HAVE_MMAP 0
#endif

#include "kernels/kernel_table.h"
#include "tests/support/test_random.h"

namespace egp::test {

// `count` floats whose last element ends exactly where an inaccessible page starts (and with an
// inaccessible page before the first one), so a SIMD tail that reads or writes past the end faults
// at once, with or without a sanitizer. Contents start as a fixed sentinel.
class GuardedBuffer {
 public:
  static constexpr float kSentinel = 1234.5f;

  explicit GuardedBuffer(size_t count) : count_(count) {
#if EGP_TEST_HAVE_MMAP
#if defined(_WIN32)
    SYSTEM_INFO info;
    GetSystemInfo(&info);
    page_ = info.dwPageSize;
#else
    page_ = static_cast<size_t>(sysconf(_SC_PAGESIZE));
#endif
    const size_t bytes = count * sizeof(float);
    const size_t body = (bytes + page_ - 1) / page_ * page_;
    map_bytes_ = body + 2 * page_;
#if defined(_WIN32)
    void* base = VirtualAlloc(nullptr, map_bytes_, MEM_RESERVE | MEM_COMMIT, PAGE_READWRITE);
    REQUIRE(base != nullptr);
    map_ = static_cast<unsigned char*>(base);
    DWORD old = 0;
    REQUIRE(VirtualProtect(map_, page_, PAGE_NOACCESS, &old));
    REQUIRE(VirtualProtect(map_ + page_ + body, page_, PAGE_NOACCESS, &old));
#else
    void* base = mmap(nullptr, map_bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    REQUIRE((base != MAP_FAILED));
    map_ = static_cast<unsigned char*>(base);
    REQUIRE(mprotect(map_, page_, PROT_NONE) == 0);
    REQUIRE(mprotect(map_ + page_ + body, page_, PROT_NONE) == 0);
#endif
    data_ = reinterpret_cast<float*>(map_ + page_ + (body - bytes));
#else
    storage_.resize(count);
    data_ = storage_.data();
#endif
    for (size_t i = 0; i < count_; ++i) data_[i] = kSentinel;
  }
  explicit GuardedBuffer(const std::vector<float>& values) : GuardedBuffer(values.size()) {
    if (!values.empty()) std::memcpy(data_, values.data(), values.size() * sizeof(float));
  }
  GuardedBuffer(const GuardedBuffer&) = delete;
  GuardedBuffer& operator=(const GuardedBuffer&) = delete;
  ~GuardedBuffer() {
#if EGP_TEST_HAVE_MMAP && defined(_WIN32)
    VirtualFree(map_, 0, MEM_RELEASE);
#elif EGP_TEST_HAVE_MMAP
    munmap(map_, map_bytes_);
#endif
  }

  float* data() { return data_; }
  const float* data() const { return data_; }
  size_t size() const { return count_; }
  float& operator[](size_t i) { return data_[i]; }
  std::vector<float> to_vector() const { return std::vector<float>(data_, data_ + count_); }

 private:
  size_t count_ = 0;
  float* data_ = nullptr;
#if EGP_TEST_HAVE_MMAP
  size_t page_ = 0;
  size_t map_bytes_ = 0;
  unsigned char* map_ = nullptr;
#else
  std::vector<float> storage_;
#endif
};

// The optimized tables this machine can run (scalar always; AVX2/AVX-512 or NEON when present).
inline std::vector<const kernels::KernelTable*> available_tables() {
  std::vector<const kernels::KernelTable*> tables;
  for (kernels::Isa isa : kernels::kAllIsas) {
    if (!kernels::isa_available(isa)) continue;
    const kernels::KernelTable& t = kernels::kernel_table(isa);
    REQUIRE(t.isa == isa);
    tables.push_back(&t);
  }
  return tables;
}

struct Tolerance {
  double abs;
  double rel;
};

inline constexpr Tolerance kExact{0.0, 0.0};

// NaN must meet NaN, an infinity the same infinity; otherwise |got - want| <= abs + rel * |want|
// (signed zeros compare equal). Reports up to 5 mismatches and returns the number of them.
inline size_t expect_close(const float* got, const float* want, size_t n, Tolerance tol, const char* what) {
  size_t bad = 0;
  for (size_t i = 0; i < n; ++i) {
    const double g = got[i];
    const double w = want[i];
    bool ok;
    if (std::isnan(w) || std::isnan(g)) {
      ok = std::isnan(w) && std::isnan(g);
    } else if (std::isinf(w) || std::isinf(g)) {
      ok = g == w;
    } else {
      ok = std::fabs(g - w) <= tol.abs + tol.rel * std::fabs(w);
    }
    if (!ok) {
      if (bad < 5) {
        FAIL_CHECK(std::string(what) << ": element " << i << " of " << n << ": got " << got[i] << " want " << want[i]
                        << " (|diff| " << std::fabs(g - w) << ", allowed " << tol.abs + tol.rel * std::fabs(w)
                        << ")");
      }
      ++bad;
    }
  }
  if (bad > 5) FAIL_CHECK(std::string(what) << ": " << bad << " mismatches in all");
  return bad;
}

inline size_t expect_close(const std::vector<float>& got, const std::vector<float>& want, Tolerance tol,
                           const char* what) {
  REQUIRE(got.size() == want.size());
  return expect_close(got.data(), want.data(), got.size(), tol, what);
}

// Lengths at and around every vector width (4, 8, 16 floats) and a few primes.
inline const std::vector<size_t>& edge_lengths() {
  static const std::vector<size_t> lengths = {0,  1,  2,  3,  4,  5,  7,   8,   9,   11,  13,  15,  16,  17,  23,
                                              31, 32, 33, 47, 48, 49, 63,  64,  65,  79,  96,  97,  127, 128, 129,
                                              191, 240, 241, 257, 1021, 4099};
  return lengths;
}

// Channel counts at and around the vector widths and chunk sizes (4 vectors) of every ISA.
inline const std::vector<int>& edge_channels() {
  static const std::vector<int> channels = {1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 32, 33, 63, 64, 65, 67, 96, 129};
  return channels;
}

// Splits [0, n) into random consecutive ranges (as a thread pool would) and calls f(begin, end).
template <class F>
void for_random_ranges(std::mt19937_64& rng, size_t n, F&& f) {
  size_t begin = 0;
  while (begin < n) {
    const size_t len = 1 + static_cast<size_t>(random_int(rng, 0, static_cast<int>(n - begin) - 1));
    f(begin, begin + len);
    begin += len;
  }
}

}  // namespace egp::test

// Partial vectors through a small stack copy, for vocabularies without masked loads (NEON, NEON
// fp16, scalar). Included by those headers after their Elem, Vec, kWidth, load and store.
#pragma once

#include <cstddef>

namespace egp::kernels::simd {
namespace {

struct Tail {
  size_t n;  // valid lanes, < kWidth
};
inline Tail tail(size_t n) { return {n}; }

inline Vec load(const Elem* p, Tail t) {
  Elem tmp[kWidth] = {};
  for (size_t i = 0; i < t.n; ++i) tmp[i] = p[i];
  return load(tmp);
}
inline void store(Elem* p, Vec v, Tail t) {
  Elem tmp[kWidth];
  store(tmp, v);
  for (size_t i = 0; i < t.n; ++i) p[i] = tmp[i];
}

}  // namespace
}  // namespace egp::kernels::simd

// The one header an op's source includes: the vocabulary of the ISA this object is compiled for
// (kernels/CMakeLists.txt compiles each op once per ISA with EGP_SIMD_ISA_<NAME> and that ISA's
// flags), the name of the function it defines (EGP_KERNEL(add) is add_avx2 in the AVX2 object),
// and the loops every op shares. Every ISA header has the same vocabulary:
//   Elem, Vec, kWidth                      storage element, vector, lanes
//   load/store(p[, Tail]), tail(n)         full and partial (n < kWidth lanes, the rest 0) vectors
//   splat, zero, add, sub, mul, div, fma (a * b + c), max
//   NanMask, no_nan, nan_of, either,       NaN tracking for pools where max() may drop a NaN
//     with_nan, kMaxPropagatesNan           (empty types where it cannot)
//   Acc, widen, add/sub on Acc, mean_of    sums wider than Elem (global_average_pool)
//   sigmoid, swish                         the activations
// The float vocabularies add the pieces simd/logistic.h builds sigmoid and swish from (neg, fnma,
// min, clamp_keep_nan, pow2_of_biased, zero_below); the fp16 one has its own activations.
// Below them: activate(), map() over an array, and One/Four packs of vectors for ops that walk
// several vectors of channels together.
#pragma once

#include <cstddef>
#include <type_traits>

// One<Vec> and Four<Vec> hold x86 vectors, whose typedefs carry __may_alias__; as a template
// argument that attribute is dropped (GCC warns), which is harmless: a pack is never used to
// alias other memory. Only op sources include this header, so the setting stays in them.
#pragma GCC diagnostic ignored "-Wignored-attributes"

#if defined(EGP_SIMD_ISA_SCALAR)
#include "kernels/simd/scalar.h"
#include "kernels/simd/logistic.h"
#define EGP_KERNEL(op) op##_scalar
#elif defined(EGP_SIMD_ISA_AVX2)
#include "kernels/simd/avx2.h"
#include "kernels/simd/logistic.h"
#define EGP_KERNEL(op) op##_avx2
#elif defined(EGP_SIMD_ISA_AVX512)
#include "kernels/simd/avx512.h"
#include "kernels/simd/logistic.h"
#define EGP_KERNEL(op) op##_avx512
#elif defined(EGP_SIMD_ISA_NEON)
#include "kernels/simd/neon.h"
#include "kernels/simd/logistic.h"
#define EGP_KERNEL(op) op##_neon
#elif defined(EGP_SIMD_ISA_NEON_F16)
#include "kernels/simd/neon_f16.h"
#define EGP_KERNEL(op) op##_neon_f16
#else
#error "kernels/simd/simd.h: compile through kernels/CMakeLists.txt, which defines EGP_SIMD_ISA_<NAME>"
#endif

// Inlining decided by measurement where GCC's own choice was slower (each use says what it saved).
#if defined(_MSC_VER) && !defined(__clang__)
#define EGP_SIMD_ALWAYS_INLINE __forceinline
#define EGP_SIMD_NOINLINE __declspec(noinline)
#else
#define EGP_SIMD_ALWAYS_INLINE inline __attribute__((always_inline))
#define EGP_SIMD_NOINLINE __attribute__((noinline))
#endif

namespace egp::kernels::simd {
namespace {

// Vectors of channels the pools sum in one pass over the pixels: four, or sixteen single floats.
inline constexpr int kPoolVectors = kWidth == 1 ? 16 : 4;

inline Vec activate(Vec x, bool swish_it) { return swish_it ? swish(x) : x; }

// y[i] = F(x[i]) for i < n, four independent vectors per step (the exp/divide chain is long;
// one vector at a time is latency-bound), then one, then a partial one. In place allowed. The
// scalar build (one float per vector) skips the four-way step: bench/kernels measured its plain
// loop at 5.6 ms against 6.0 ms for swish on 128x128x96.
template <Vec (*F)(Vec)>
inline void map(const Elem* x, Elem* y, size_t n) {
  size_t i = 0;
  for (; kWidth > 1 && i + 4 * kWidth <= n; i += 4 * kWidth) {
    const Vec a = load(x + i), b = load(x + i + kWidth), c = load(x + i + 2 * kWidth), d = load(x + i + 3 * kWidth);
    store(y + i, F(a));
    store(y + i + kWidth, F(b));
    store(y + i + 2 * kWidth, F(c));
    store(y + i + 3 * kWidth, F(d));
  }
  for (; i + kWidth <= n; i += kWidth) store(y + i, F(load(x + i)));
  if (i < n) store(y + i, F(load(x + i, tail(n - i))), tail(n - i));
}

// One or four vectors of channels that an op walks together, with named members: GCC keeps a
// runtime-indexed array of vectors on the stack, named fields in registers.
template <class T>
struct One {
  T a;
};
template <class T>
struct Four {
  T a, b, c, d;
};
// Sixteen one-float "vectors" for the scalar vocabulary's wide pack (4 SSE/NEON registers once
// the compiler vectorises the member loops).
template <class T>
struct Sixteen {
  T v[16];
};
// Vectors in a pack (a Pack<char> holds one char per vector).
template <template <class> class Pack>
inline constexpr size_t kPackVectors = sizeof(Pack<char>);
template <template <class> class Pack>
inline constexpr size_t kPackWidth = kPackVectors<Pack> * kWidth;  // channels per pack

// The widest pack an op walks at a time: four vectors, or sixteen one-float ones.
template <class T>
using WidePack = typename std::conditional<kWidth == 1, Sixteen<T>, Four<T>>::type;

// f applied member by member: (Pack<T>, Pack<U>) -> Pack<f's result>.
template <class T, class U, class F>
inline auto zip(One<T> x, One<U> y, F f) -> One<decltype(f(x.a, y.a))> {
  return {f(x.a, y.a)};
}
template <class T, class U, class F>
inline auto zip(Four<T> x, Four<U> y, F f) -> Four<decltype(f(x.a, y.a))> {
  return {f(x.a, y.a), f(x.b, y.b), f(x.c, y.c), f(x.d, y.d)};
}
template <class T, class U, class F>
inline auto zip(const Sixteen<T>& x, const Sixteen<U>& y, F f) -> Sixteen<decltype(f(x.v[0], y.v[0]))> {
  Sixteen<decltype(f(x.v[0], y.v[0]))> r;
  for (int i = 0; i < 16; ++i) r.v[i] = f(x.v[i], y.v[i]);
  return r;
}
template <template <class> class Pack, class T>
inline Pack<T> broadcast(T v) {
  if constexpr (kPackVectors<Pack> == 16) {
    Pack<T> r;
    for (T& x : r.v) x = v;
    return r;
  } else if constexpr (kPackVectors<Pack> == 4) {
    return {v, v, v, v};
  } else {
    return {v};
  }
}

// Full packs, or a One whose vector is partial (`t`) when `kPartial`.
template <template <class> class Pack, bool kPartial = false>
inline Pack<Vec> load_pack(const Elem* p, Tail t) {
  if constexpr (kPackVectors<Pack> == 16) {
    Pack<Vec> r;
    for (int i = 0; i < 16; ++i) r.v[i] = load(p + kWidth * i);
    return r;
  } else if constexpr (kPackVectors<Pack> == 4) {
    return {load(p), load(p + kWidth), load(p + 2 * kWidth), load(p + 3 * kWidth)};
  } else if constexpr (kPartial) {
    return {load(p, t)};
  } else {
    return {load(p)};
  }
}
template <bool kPartial = false, template <class> class Pack>
inline void store_pack(Elem* p, const Pack<Vec>& v, Tail t) {
  if constexpr (kPackVectors<Pack> == 16) {
    for (int i = 0; i < 16; ++i) store(p + kWidth * i, v.v[i]);
  } else if constexpr (kPackVectors<Pack> == 4) {
    store(p, v.a);
    store(p + kWidth, v.b);
    store(p + 2 * kWidth, v.c);
    store(p + 3 * kWidth, v.d);
  } else if constexpr (kPartial) {
    store(p, v.a, t);
  } else {
    store(p, v.a);
  }
}

}  // namespace
}  // namespace egp::kernels::simd

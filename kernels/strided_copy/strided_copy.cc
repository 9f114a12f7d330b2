// The portable strided copy (memcpy for contiguous rows, a cache-blocked loop for 2-D
// transposes), compiled per ISA like every op so each table has its own; it needs no SIMD
// vocabulary (memory-bound: hand-written SIMD copies measured no faster).
#include <cstring>

#include "kernels/simd/simd.h"
#include "kernels/strided_copy/strided_copy.h"

namespace egp::kernels {
namespace {
// Tile edge of the blocked 2-D transpose: 32x32 elements in and out stay within L1.
constexpr int64_t kTile = 32;

// dst[i*ds0 + j*ds1] = src[i*ss0 + j*ss1] over [i0, i1) x [0, n1), blocked so both sides touch
// cache lines a tile at a time.
template <typename Element>
void copy_2d_blocked(const Element* src, Element* dst, int64_t i0, int64_t i1, int64_t n1, int64_t ss0, int64_t ss1,
                     int64_t ds0, int64_t ds1) {
  for (int64_t ib = i0; ib < i1; ib += kTile) {
    const int64_t ie = ib + kTile < i1 ? ib + kTile : i1;
    for (int64_t jb = 0; jb < n1; jb += kTile) {
      const int64_t je = jb + kTile < n1 ? jb + kTile : n1;
      for (int64_t i = ib; i < ie; ++i) {
        const Element* s = src + i * ss0;
        Element* t = dst + i * ds0;
        for (int64_t j = jb; j < je; ++j) t[j * ds1] = s[j * ss1];
      }
    }
  }
}

template <typename Element>
void copy_row(const Element* src, Element* dst, int64_t n, int64_t ss, int64_t ds) {
  if (ss == 1 && ds == 1) {
    std::memcpy(dst, src, static_cast<size_t>(n) * sizeof(Element));
  } else if (ds == 1) {
    for (int64_t j = 0; j < n; ++j) dst[j] = src[j * ss];
  } else {
    for (int64_t j = 0; j < n; ++j) dst[j * ds] = src[j * ss];
  }
}

template <typename Element>
void copy_strided(const StridedCopyParams& p, const Element* src, Element* dst, int64_t begin, int64_t end) {
  const int r = p.rank;
  const int64_t n_inner = p.dims[r - 1], ss = p.src_strides[r - 1], ds = p.dst_strides[r - 1];
  if (r == 1) {
    copy_row(src + begin * ss, dst + begin * ds, end - begin, ss, ds);
    return;
  }
  // Contiguous on one side only: a transpose of the two innermost dimensions, done in tiles.
  const bool transposed = (ss == 1) != (ds == 1) && n_inner >= kTile && p.dims[r - 2] >= kTile;
  if (transposed && r == 2) {
    copy_2d_blocked(src, dst, begin, end, n_inner, p.src_strides[0], ss, p.dst_strides[0], ds);
    return;
  }
  // Odometer over the dimensions between the outermost and the two (or one) innermost.
  const int loop_dims = transposed ? r - 2 : r - 1;  // dims [0, loop_dims) are iterated here
  int64_t index[kMaxCopyRank] = {};
  for (int64_t outer = begin; outer < end; ++outer) {
    index[0] = outer;
    for (int d = 1; d < loop_dims; ++d) index[d] = 0;
    for (;;) {
      int64_t s = 0, t = 0;
      for (int d = 0; d < loop_dims; ++d) {
        s += index[d] * p.src_strides[d];
        t += index[d] * p.dst_strides[d];
      }
      if (transposed) {
        copy_2d_blocked(src + s, dst + t, 0, p.dims[r - 2], n_inner, p.src_strides[r - 2], ss, p.dst_strides[r - 2], ds);
      } else {
        copy_row(src + s, dst + t, n_inner, ss, ds);
      }
      int d = loop_dims - 1;
      while (d >= 1 && ++index[d] == p.dims[d]) index[d--] = 0;
      if (d < 1) break;
    }
  }
}

}  // namespace

void EGP_KERNEL(strided_copy)(const StridedCopyParams& p, const simd::Elem* src, simd::Elem* dst, int64_t begin,
                              int64_t end) {
  copy_strided(p, src, dst, begin, end);
}

}  // namespace egp::kernels

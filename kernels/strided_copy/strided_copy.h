// Strided copy: the one kernel behind every data-movement op the converter cannot turn into a
// view (transpose of any permutation, slice, gather with constant indices, expand, one input of a
// concat). For every index i of `dims` (row-major):
//   dst[sum_d i_d * dst_strides[d]] = src[sum_d i_d * src_strides[d]]
// Strides count elements and may be 0 (broadcast) or negative (a reversed slice) on the source.
#pragma once

#include <cstdint>

namespace egp::kernels {

inline constexpr int kMaxCopyRank = 6;

struct StridedCopyParams {
  int rank = 1;  // 1..kMaxCopyRank
  int64_t dims[kMaxCopyRank] = {};
  int64_t src_strides[kMaxCopyRank] = {};
  int64_t dst_strides[kMaxCopyRank] = {};
};

// Copies the elements whose outermost index lies in [begin, end), 0 <= begin <= end <= dims[0].
// The caller guarantees every address lies in its buffer and that distinct indices write
// distinct destination elements; src and dst must not overlap. Disjoint outer ranges may run
// concurrently. Exact.
using StridedCopyFn = void (*)(const StridedCopyParams& params, const float* src, float* dst, int64_t begin,
                               int64_t end);
// The same over halves (an fp16 session): the bits move unchanged.
using StridedCopyF16Fn = void (*)(const StridedCopyParams& params, const uint16_t* src, uint16_t* dst, int64_t begin,
                                  int64_t end);

void strided_copy_ref(const StridedCopyParams& params, const float* src, float* dst, int64_t begin, int64_t end);
void strided_copy_ref_f16(const StridedCopyParams& params, const uint16_t* src, uint16_t* dst, int64_t begin,
                          int64_t end);

// Rewrites params into the fewest dimensions that address the same elements: drops size-1
// dimensions and merges a dimension into its inner neighbour when both strides continue it.
// The outermost dimension may change, so ranges for the kernel are taken after this.
void coalesce_strided_copy(StridedCopyParams* params);

}  // namespace egp::kernels

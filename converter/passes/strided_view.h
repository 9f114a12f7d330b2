// A logical (ONNX-order) tensor as a strided window on the stored bytes of another value: what
// the data-movement lowering composes Transpose, Reshape, Slice, Gather and Expand into, so a
// chain of them costs at most one copy (and none when the window is the stored bytes).
#pragma once

#include <cstdint>
#include <vector>

#include "converter/ir/graph.h"

namespace egp::convert {

struct StridedView {
  ValueId base = kNoValue;       // a value the runtime stores
  int64_t offset = 0;            // elements into base
  Shape shape;                   // logical shape
  std::vector<int64_t> strides;  // elements of base per logical step (0 = broadcast, < 0 = reversed)
};

// Element strides of a value's logical (ONNX) dimensions in its stored order: 4-D activations
// are stored NHWC (unless flat), everything else row-major.
std::vector<int64_t> stored_strides(const Value& v);

// The whole of `id` as stored.
StridedView whole_value(const Graph& graph, ValueId id);

// True when `view` addresses every element of its base in the order a value of shape
// `view.shape` stored with `strides` would hold them (so the bytes need no copy).
bool is_stored_order(const Graph& graph, const StridedView& view, const std::vector<int64_t>& strides);

// View transforms; false when the result is not one strided window (reshape only).
bool reshape_view(const StridedView& in, const Shape& shape, StridedView* out);
StridedView transpose_view(const StridedView& in, const std::vector<int64_t>& perm);
// Per axis: first index, step (may be negative) and count.
StridedView slice_view(const StridedView& in, const std::vector<int64_t>& start, const std::vector<int64_t>& step,
                       const Shape& count);
// Fixes axis at `index` and drops it.
StridedView select_view(const StridedView& in, int64_t axis, int64_t index);
// Numpy broadcast to `shape` (right-aligned; size-1 axes get stride 0).
StridedView expand_view(const StridedView& in, const Shape& shape);

}  // namespace egp::convert

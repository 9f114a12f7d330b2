// Small pieces of ONNX operator semantics shared by shape inference and constant evaluation.
#pragma once

#include <cstdint>
#include <vector>

#include "base/status.h"
#include "converter/ir/graph.h"

namespace egp::convert {

// Normalises a possibly negative axis against `rank`; false when out of range.
bool normalize_axis(int64_t axis, int64_t rank, int64_t* out);

// Sets (*mask)[axis] for each of `axes`, normalised against mask->size(); false when one is out
// of range.
bool mark_axes(const std::vector<int64_t>& axes, std::vector<bool>* mask);

// Numpy-style broadcast of two shapes; false when incompatible.
bool broadcast_shapes(const Shape& a, const Shape& b, Shape* out);

// Row-major strides of a shape.
std::vector<int64_t> strides_of(const Shape& shape);

// A Slice resolved against the input shape: for every axis the first index, step and count.
struct SliceRange {
  std::vector<int64_t> start;
  std::vector<int64_t> step;
  std::vector<int64_t> count;
};
Status resolve_slice(const Graph& graph, int node_index, SliceRange* range);

// The constant data of input `i` of a node, or nullptr when absent or not constant.
const TensorData* constant_input(const Graph& graph, const Node& node, size_t i);

// Reads an axes list from the attribute (older opsets) or from input `input_index` (newer
// opsets). `present` is false when neither is given.
Status read_axes(const Graph& graph, int node_index, size_t input_index, std::vector<int64_t>* axes,
                 bool* present);

}  // namespace egp::convert

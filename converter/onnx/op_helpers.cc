#include "converter/onnx/op_helpers.h"

#include <algorithm>

namespace egp::convert {

bool normalize_axis(int64_t axis, int64_t rank, int64_t* out) {
  if (axis < -rank || axis >= rank) return false;
  *out = axis < 0 ? axis + rank : axis;
  return true;
}

bool mark_axes(const std::vector<int64_t>& axes, std::vector<bool>* mask) {
  for (int64_t a : axes) {
    int64_t axis;
    if (!normalize_axis(a, static_cast<int64_t>(mask->size()), &axis)) return false;
    (*mask)[axis] = true;
  }
  return true;
}

bool broadcast_shapes(const Shape& a, const Shape& b, Shape* out) {
  size_t rank = std::max(a.size(), b.size());
  Shape result(rank);
  for (size_t i = 0; i < rank; ++i) {
    int64_t da = i < rank - a.size() ? 1 : a[i - (rank - a.size())];
    int64_t db = i < rank - b.size() ? 1 : b[i - (rank - b.size())];
    if (da != db && da != 1 && db != 1) return false;
    result[i] = da == 1 ? db : da;
  }
  *out = std::move(result);
  return true;
}

std::vector<int64_t> strides_of(const Shape& shape) {
  std::vector<int64_t> strides(shape.size(), 1);
  for (size_t i = shape.size(); i-- > 1;) strides[i - 1] = strides[i] * shape[i];
  return strides;
}

const TensorData* constant_input(const Graph& graph, const Node& node, size_t i) {
  if (i >= node.inputs.size() || node.inputs[i] == kNoValue) return nullptr;
  return graph.value(node.inputs[i]).data.get();
}

static std::vector<int64_t> tensor_ints(const TensorData& t) {
  std::vector<int64_t> v(t.numel());
  for (int64_t i = 0; i < t.numel(); ++i) v[i] = t.as_int(i);
  return v;
}

Status read_axes(const Graph& graph, int node_index, size_t input_index, std::vector<int64_t>* axes,
                 bool* present) {
  const Node& node = graph.node(node_index);
  *present = false;
  if (node.has_attr("axes")) {
    *axes = node.attr_ints("axes");
    *present = true;
    return Status::ok_status();
  }
  if (input_index < node.inputs.size() && node.inputs[input_index] != kNoValue) {
    const TensorData* t = constant_input(graph, node, input_index);
    if (!t) return unsupported("non-constant axes input on " + graph.describe_node(node_index));
    *axes = tensor_ints(*t);
    *present = true;
  }
  return Status::ok_status();
}

Status resolve_slice(const Graph& graph, int node_index, SliceRange* range) {
  const Node& node = graph.node(node_index);
  const Shape& in = graph.value(node.inputs[0]).shape;
  const int64_t rank = static_cast<int64_t>(in.size());
  std::vector<int64_t> starts, ends, axes, steps;
  if (graph.opset < 10) {
    starts = node.attr_ints("starts");
    ends = node.attr_ints("ends");
    axes = node.attr_ints("axes");
  } else {
    const TensorData* s = constant_input(graph, node, 1);
    const TensorData* e = constant_input(graph, node, 2);
    if (!s || !e) return unsupported("non-constant starts/ends on " + graph.describe_node(node_index));
    starts = tensor_ints(*s);
    ends = tensor_ints(*e);
    if (node.inputs.size() > 3 && node.inputs[3] != kNoValue) {
      const TensorData* a = constant_input(graph, node, 3);
      if (!a) return unsupported("non-constant axes on " + graph.describe_node(node_index));
      axes = tensor_ints(*a);
    }
    if (node.inputs.size() > 4 && node.inputs[4] != kNoValue) {
      const TensorData* st = constant_input(graph, node, 4);
      if (!st) return unsupported("non-constant steps on " + graph.describe_node(node_index));
      steps = tensor_ints(*st);
    }
  }
  if (axes.empty()) {
    for (size_t i = 0; i < starts.size(); ++i) axes.push_back(static_cast<int64_t>(i));
  }
  if (steps.empty()) steps.assign(starts.size(), 1);
  if (starts.size() != ends.size() || starts.size() != axes.size() || starts.size() != steps.size()) {
    return invalid_model("inconsistent starts/ends/axes/steps on " + graph.describe_node(node_index));
  }
  range->start.assign(rank, 0);
  range->step.assign(rank, 1);
  range->count = in;
  for (size_t i = 0; i < axes.size(); ++i) {
    int64_t axis;
    if (!normalize_axis(axes[i], rank, &axis)) {
      return invalid_model("slice axis out of range on " + graph.describe_node(node_index));
    }
    const int64_t dim = in[axis];
    if (steps[i] == 0) return invalid_model("slice step 0 on " + graph.describe_node(node_index));
    if (dim == 0) {
      range->count[axis] = 0;
      continue;
    }
    // Steps beyond the dimension select the same elements as dim + 1 and keep the arithmetic safe.
    const int64_t step = std::clamp<int64_t>(steps[i], -(dim + 1), dim + 1);
    int64_t start = starts[i];
    int64_t end = ends[i];
    if (start < 0) start += dim;
    if (end < 0) end += dim;
    if (step > 0) {
      start = std::clamp<int64_t>(start, 0, dim);
      end = std::clamp<int64_t>(end, 0, dim);
    } else {
      start = std::clamp<int64_t>(start, 0, dim - 1);
      end = std::clamp<int64_t>(end, -1, dim - 1);
    }
    const int64_t span = end - start;
    int64_t count = step > 0 ? (span + step - 1) / step : (span + step + 1) / step;
    range->start[axis] = start;
    range->step[axis] = step;
    range->count[axis] = std::max<int64_t>(count, 0);
  }
  return Status::ok_status();
}

}  // namespace egp::convert

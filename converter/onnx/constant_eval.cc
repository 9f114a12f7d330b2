#include "converter/onnx/constant_eval.h"

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "converter/onnx/op_helpers.h"

namespace egp::convert {
namespace {

// Copies element `from` of src to element `to` of dst (same element family).
void copy_element(const TensorData& src, int64_t from, TensorData* dst, int64_t to) {
  if (src.type == ElemType::kFloat32) {
    dst->floats[to] = src.floats[from];
  } else {
    dst->ints[to] = src.ints[from];
  }
}

TensorData make_like(ElemType type, const Shape& dims) {
  TensorData t;
  t.type = type;
  t.dims = dims;
  if (type == ElemType::kFloat32) {
    t.floats.assign(shape_numel(dims), 0.0f);
  } else {
    t.ints.assign(shape_numel(dims), 0);
  }
  return t;
}

// Maps a flat index of `out_shape` to the flat index of a broadcast input of shape `in_shape`.
int64_t broadcast_index(int64_t flat, const Shape& out_shape, const Shape& in_shape) {
  int64_t index = 0;
  int64_t in_stride = 1;
  const size_t offset = out_shape.size() - in_shape.size();
  for (size_t d = out_shape.size(); d-- > 0;) {
    int64_t coord = flat % out_shape[d];
    flat /= out_shape[d];
    if (d < offset) continue;
    int64_t in_dim = in_shape[d - offset];
    if (in_dim != 1) index += coord * in_stride;
    in_stride *= in_dim;
  }
  return index;
}

Status eval_binary(const std::string& op, const TensorData& a, const TensorData& b, const Shape& out_shape,
                   TensorData* out) {
  if (a.type != b.type) return invalid_model(op + " on mixed element types");
  *out = make_like(a.type, out_shape);
  const int64_t n = out->numel();
  for (int64_t i = 0; i < n; ++i) {
    int64_t ia = broadcast_index(i, out_shape, a.dims);
    int64_t ib = broadcast_index(i, out_shape, b.dims);
    if (a.type == ElemType::kFloat32) {
      float x = a.floats[ia], y = b.floats[ib];
      float r = op == "Add" ? x + y : op == "Sub" ? x - y : op == "Mul" ? x * y : x / y;
      out->floats[i] = r;
    } else {
      // Wrapping arithmetic: shape math never overflows in a valid model, and a corrupt one must
      // not reach undefined behaviour.
      const int64_t x = a.ints[ia], y = b.ints[ib];
      const uint64_t ux = static_cast<uint64_t>(x), uy = static_cast<uint64_t>(y);
      if (op == "Div") {
        if (y == 0 || (y == -1 && x == std::numeric_limits<int64_t>::min())) {
          return invalid_model("integer division by zero or overflow in constant Div");
        }
        out->ints[i] = x / y;
      } else {
        out->ints[i] = static_cast<int64_t>(op == "Add" ? ux + uy : op == "Sub" ? ux - uy : ux * uy);
      }
    }
  }
  return Status::ok_status();
}

Status eval_cast(const TensorData& in, int64_t to, TensorData* out) {
  ElemType type;
  switch (to) {
    case 1: type = ElemType::kFloat32; break;
    case 6: type = ElemType::kInt32; break;
    case 7: type = ElemType::kInt64; break;
    case 9: type = ElemType::kBool; break;
    default: return unsupported("Cast to ONNX data type " + std::to_string(to));
  }
  *out = make_like(type, in.dims);
  for (int64_t i = 0; i < in.numel(); ++i) {
    if (type == ElemType::kFloat32) {
      out->floats[i] = static_cast<float>(in.as_double(i));
    } else if (type == ElemType::kBool) {
      out->ints[i] = in.as_double(i) != 0.0 ? 1 : 0;
    } else {
      // Float to integer truncates toward zero, as a C cast and ONNX Runtime do.
      int64_t v = in.type == ElemType::kFloat32 ? saturating_int(in.floats[i]) : in.ints[i];
      out->ints[i] = type == ElemType::kInt32 ? static_cast<int32_t>(v) : v;
    }
  }
  return Status::ok_status();
}

Status eval_concat(const Graph& graph, const Node& node, const Shape& out_shape, TensorData* out) {
  const TensorData& first = *graph.value(node.inputs[0]).data;
  int64_t axis;
  if (!normalize_axis(node.attr_int("axis", 0), static_cast<int64_t>(out_shape.size()), &axis)) {
    return invalid_model("Concat axis out of range");
  }
  *out = make_like(first.type, out_shape);
  int64_t outer = 1;
  for (int64_t d = 0; d < axis; ++d) outer *= out_shape[d];
  int64_t write = 0;
  for (int64_t o = 0; o < outer; ++o) {
    for (ValueId id : node.inputs) {
      const TensorData& in = *graph.value(id).data;
      if (in.type != first.type) return invalid_model("Concat on mixed element types");
      int64_t chunk = outer ? in.numel() / outer : 0;
      for (int64_t k = 0; k < chunk; ++k) copy_element(in, o * chunk + k, out, write++);
    }
  }
  return Status::ok_status();
}

Status eval_slice(const Graph& graph, int index, const TensorData& in, const Shape& out_shape, TensorData* out) {
  SliceRange range;
  EGP_RETURN_IF_ERROR(resolve_slice(graph, index, &range));
  *out = make_like(in.type, out_shape);
  const std::vector<int64_t> in_strides = strides_of(in.dims);
  for (int64_t i = 0; i < out->numel(); ++i) {
    int64_t rest = i, src = 0;
    for (size_t d = out_shape.size(); d-- > 0;) {
      int64_t coord = rest % out_shape[d];
      rest /= out_shape[d];
      src += (range.start[d] + coord * range.step[d]) * in_strides[d];
    }
    copy_element(in, src, out, i);
  }
  return Status::ok_status();
}

Status eval_transpose(const Node& node, const TensorData& in, const Shape& out_shape, TensorData* out) {
  const size_t rank = in.dims.size();
  std::vector<int64_t> perm = node.attr_ints("perm");
  if (perm.empty()) {
    for (size_t d = 0; d < rank; ++d) perm.push_back(static_cast<int64_t>(rank - 1 - d));
  }
  *out = make_like(in.type, out_shape);
  const std::vector<int64_t> in_strides = strides_of(in.dims);
  for (int64_t i = 0; i < out->numel(); ++i) {
    int64_t rest = i, src = 0;
    for (size_t d = rank; d-- > 0;) {
      int64_t coord = rest % out_shape[d];
      rest /= out_shape[d];
      src += coord * in_strides[perm[d]];
    }
    copy_element(in, src, out, i);
  }
  return Status::ok_status();
}

Status eval_gather(const Node& node, const TensorData& data, const TensorData& indices, const Shape& out_shape,
                   TensorData* out) {
  const int64_t rank = static_cast<int64_t>(data.dims.size());
  int64_t axis;
  if (!normalize_axis(node.attr_int("axis", 0), rank, &axis)) return invalid_model("Gather axis out of range");
  *out = make_like(data.type, out_shape);
  int64_t outer = 1, inner = 1;
  for (int64_t d = 0; d < axis; ++d) outer *= data.dims[d];
  for (int64_t d = axis + 1; d < rank; ++d) inner *= data.dims[d];
  const int64_t dim = data.dims[axis];
  int64_t write = 0;
  for (int64_t o = 0; o < outer; ++o) {
    for (int64_t k = 0; k < indices.numel(); ++k) {
      int64_t idx = indices.as_int(k);
      if (idx < 0) idx += dim;
      if (idx < 0 || idx >= dim) return invalid_model("Gather index out of range");
      for (int64_t j = 0; j < inner; ++j) copy_element(data, (o * dim + idx) * inner + j, out, write++);
    }
  }
  return Status::ok_status();
}

Status eval_reduce_sum(const Graph& graph, int index, const TensorData& in, const Shape& out_shape,
                       TensorData* out) {
  const Node& node = graph.node(index);
  std::vector<int64_t> axes;
  bool present;
  EGP_RETURN_IF_ERROR(read_axes(graph, index, 1, &axes, &present));
  const int64_t rank = static_cast<int64_t>(in.dims.size());
  std::vector<bool> reduce(rank, false);
  if (axes.empty()) {
    // Empty axes reduce everything, unless noop_with_empty_axes asks for identity.
    if (node.attr_int("noop_with_empty_axes", 0)) {
      *out = in;
      out->dims = out_shape;
      return Status::ok_status();
    }
    reduce.assign(rank, true);
  }
  if (!mark_axes(axes, &reduce)) return invalid_model("ReduceSum axis out of range");
  // Accumulate in double over the kept index; element counts here are tiny.
  std::vector<double> acc(shape_numel(out_shape), 0.0);
  for (int64_t i = 0; i < in.numel(); ++i) {
    int64_t rest = i, dst = 0, dst_stride = 1;
    for (int64_t d = rank; d-- > 0;) {
      int64_t coord = rest % in.dims[d];
      rest /= in.dims[d];
      if (!reduce[d]) {
        dst += coord * dst_stride;
        dst_stride *= in.dims[d];
      }
    }
    acc[dst] += in.as_double(i);
  }
  *out = make_like(in.type, out_shape);
  for (size_t i = 0; i < acc.size(); ++i) {
    if (in.type == ElemType::kFloat32) {
      out->floats[i] = static_cast<float>(acc[i]);
    } else {
      out->ints[i] = saturating_int(acc[i]);
    }
  }
  return Status::ok_status();
}

}  // namespace

bool is_evaluable(const Node& node) {
  static const std::set<std::string> kOps = {
      "Constant", "ConstantOfShape", "Identity", "Cast",  "Concat",    "Slice", "Reshape",
      "Transpose", "Shape",          "Gather",   "Unsqueeze", "Squeeze", "Flatten", "Relu",
      "Sigmoid",  "ReduceSum",       "Add",      "Sub",   "Mul",       "Div",     "Expand", "Equal", "Where"};
  return node.domain == Domain::kOnnx && kOps.count(node.op_type) != 0;
}

Status evaluate_node(const Graph& graph, int index, std::vector<TensorData>* outputs) {
  const Node& node = graph.node(index);
  const std::string& op = node.op_type;
  if (!is_evaluable(node) || node.outputs.empty()) {
    return unsupported("cannot constant-fold " + graph.describe_node(index));
  }
  const Shape& out_shape = graph.value(node.outputs[0]).shape;
  auto input = [&](size_t i) -> const TensorData* { return constant_input(graph, node, i); };
  outputs->assign(1, TensorData());
  TensorData* out = &(*outputs)[0];

  if (op == "Shape") {
    const Value& in = graph.value(node.inputs[0]);
    if (!in.has_shape) return unsupported("Shape of a value without a static shape");
    int64_t rank = static_cast<int64_t>(in.shape.size());
    int64_t start = node.attr_int("start", 0), end = node.attr_int("end", rank);
    if (start < 0) start += rank;
    if (end < 0) end += rank;
    start = std::max<int64_t>(0, std::min(start, rank));
    end = std::max<int64_t>(start, std::min(end, rank));
    *out = TensorData::from_ints({end - start}, std::vector<int64_t>(in.shape.begin() + start, in.shape.begin() + end));
    return Status::ok_status();
  }
  if (op == "Constant") {
    auto it = node.attrs.find("value");
    if (it == node.attrs.end() || !it->second.t) return invalid_model("Constant without a value");
    *out = *it->second.t;
    return Status::ok_status();
  }
  for (size_t i = 0; i < node.inputs.size(); ++i) {
    if (node.inputs[i] != kNoValue && !input(i)) {
      return internal_error("evaluate_node on a non-constant input of " + graph.describe_node(index));
    }
  }
  const TensorData* a = input(0);
  if (!a) return invalid_model("missing input of " + graph.describe_node(index));

  if (op == "ConstantOfShape") {
    TensorData fill = TensorData::from_floats({1}, {0.0f});
    auto it = node.attrs.find("value");
    if (it != node.attrs.end() && it->second.t) fill = *it->second.t;
    if (fill.numel() != 1) return invalid_model("ConstantOfShape value must have one element");
    *out = make_like(fill.type, out_shape);
    for (int64_t i = 0; i < out->numel(); ++i) copy_element(fill, 0, out, i);
    return Status::ok_status();
  }
  if (op == "Identity" || op == "Reshape" || op == "Flatten" || op == "Squeeze" || op == "Unsqueeze") {
    *out = *a;
    out->dims = out_shape;
    return Status::ok_status();
  }
  if (op == "Cast") return eval_cast(*a, node.attr_int("to", 1), out);
  if (op == "Concat") return eval_concat(graph, node, out_shape, out);
  if (op == "Slice") return eval_slice(graph, index, *a, out_shape, out);
  if (op == "Transpose") return eval_transpose(node, *a, out_shape, out);
  if (op == "Gather") {
    if (!input(1)) return invalid_model("Gather without indices");
    return eval_gather(node, *a, *input(1), out_shape, out);
  }
  if (op == "ReduceSum") return eval_reduce_sum(graph, index, *a, out_shape, out);
  if (op == "Expand") {
    *out = make_like(a->type, out_shape);
    for (int64_t i = 0; i < out->numel(); ++i) copy_element(*a, broadcast_index(i, out_shape, a->dims), out, i);
    return Status::ok_status();
  }
  if (op == "Relu" || op == "Sigmoid") {
    if (a->type != ElemType::kFloat32) return unsupported(op + " on integers");
    *out = *a;
    for (float& v : out->floats) v = op == "Relu" ? std::max(v, 0.0f) : 1.0f / (1.0f + std::exp(-v));
    return Status::ok_status();
  }
  if (!input(1)) return invalid_model("missing second input of " + graph.describe_node(index));
  if (op == "Equal" || op == "Where") {
    const TensorData* b = input(1);
    const TensorData* c = op == "Where" ? input(2) : nullptr;
    if (op == "Where" && (!c || b->type != c->type)) return invalid_model("Where operands on " + graph.describe_node(index));
    *out = make_like(op == "Equal" ? ElemType::kBool : b->type, out_shape);
    for (int64_t i = 0; i < out->numel(); ++i) {
      const int64_t ia = broadcast_index(i, out_shape, a->dims), ib = broadcast_index(i, out_shape, b->dims);
      if (op == "Equal") {
        out->ints[i] = a->as_double(ia) == b->as_double(ib);
      } else {
        const bool pick = a->as_double(ia) != 0.0;
        copy_element(pick ? *b : *c, pick ? ib : broadcast_index(i, out_shape, c->dims), out, i);
      }
    }
    return Status::ok_status();
  }
  // Binary arithmetic.
  return eval_binary(op, *a, *input(1), out_shape, out);
}

}  // namespace egp::convert

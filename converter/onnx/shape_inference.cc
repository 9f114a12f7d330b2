#include "converter/onnx/shape_inference.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "converter/onnx/constant_eval.h"
#include "converter/onnx/op_helpers.h"

namespace egp::convert {
namespace {

// Everything a per-op rule needs; out() sets output i.
struct Ctx {
  Graph& graph;
  int index;

  const Node& node() const { return graph.node(index); }
  size_t input_count() const { return node().inputs.size(); }
  bool has_input(size_t i) const { return i < node().inputs.size() && node().inputs[i] != kNoValue; }
  const Value& in(size_t i) const { return graph.value(node().inputs[i]); }
  const Shape& shape(size_t i) const { return in(i).shape; }
  const TensorData* constant(size_t i) const { return constant_input(graph, node(), i); }

  void out(size_t i, Shape shape, ElemType type = ElemType::kFloat32) {
    const Node& n = node();
    if (i >= n.outputs.size() || n.outputs[i] == kNoValue) return;
    Value& v = graph.mutable_value(n.outputs[i]);
    v.shape = std::move(shape);
    v.type = type;
    v.has_shape = true;
  }

  Status unsupported_attr(const std::string& what) const {
    return unsupported("unsupported attribute " + what + " on " + graph.describe_node(index));
  }
  Status bad(const std::string& what) const { return invalid_model(what + " on " + graph.describe_node(index)); }
  Status need_rank(size_t i, size_t rank) const {
    if (!has_input(i)) return bad("missing input " + std::to_string(i));
    if (shape(i).size() != rank) {
      return unsupported("expected a " + std::to_string(rank) + "-D input " + std::to_string(i) + " on " +
                         graph.describe_node(index));
    }
    return Status::ok_status();
  }
};

std::string ints_to_string(const std::vector<int64_t>& v) { return shape_to_string(v); }

// Bound on pads, strides and kernel sizes, so arithmetic on values from a corrupt file cannot
// overflow.
constexpr int64_t kMaxAmount = int64_t{1} << 20;

// Constant subgraphs are evaluated only up to this size (the network's are tiny).
constexpr int64_t kMaxFoldElements = int64_t{1} << 24;

// Kernel/stride/pad handling shared by Conv and MaxPool. Normalises auto_pad into explicit pads
// and writes the output spatial size.
Status infer_window(Ctx& c, int64_t kh, int64_t kw, int64_t* out_h, int64_t* out_w) {
  const Node& n = c.node();
  std::vector<int64_t> strides = n.attr_ints("strides", {1, 1});
  std::vector<int64_t> dilations = n.attr_ints("dilations", {1, 1});
  std::vector<int64_t> pads = n.attr_ints("pads", {0, 0, 0, 0});
  std::string auto_pad = n.attr_string("auto_pad", "NOTSET");
  if (strides.size() != 2 || strides[0] < 1 || strides[1] < 1 || strides[0] > kMaxAmount || strides[1] > kMaxAmount) {
    return c.unsupported_attr("strides=" + ints_to_string(strides));
  }
  if (dilations != std::vector<int64_t>{1, 1}) return c.unsupported_attr("dilations=" + ints_to_string(dilations));
  if (pads.size() != 4 || *std::min_element(pads.begin(), pads.end()) < 0 ||
      *std::max_element(pads.begin(), pads.end()) > kMaxAmount) {
    return c.unsupported_attr("pads=" + ints_to_string(pads));
  }
  const int64_t h = c.shape(0)[2], w = c.shape(0)[3];
  if (auto_pad == "SAME_UPPER" || auto_pad == "SAME_LOWER") {
    const int64_t sizes[2] = {h, w}, kernel[2] = {kh, kw};
    for (int d = 0; d < 2; ++d) {
      int64_t out = (sizes[d] + strides[d] - 1) / strides[d];
      int64_t total = std::max<int64_t>((out - 1) * strides[d] + kernel[d] - sizes[d], 0);
      int64_t small = total / 2;
      pads[d] = auto_pad == "SAME_UPPER" ? small : total - small;
      pads[d + 2] = total - pads[d];
    }
  } else if (auto_pad == "VALID") {
    pads = {0, 0, 0, 0};
  } else if (auto_pad != "NOTSET") {
    return c.unsupported_attr("auto_pad=" + auto_pad);
  }
  Node& m = c.graph.mutable_node(c.index);
  m.attrs.erase("auto_pad");
  m.set_ints("pads", pads);
  m.set_ints("strides", strides);
  *out_h = (h + pads[0] + pads[2] - kh) / strides[0] + 1;
  *out_w = (w + pads[1] + pads[3] - kw) / strides[1] + 1;
  if (h + pads[0] + pads[2] < kh || w + pads[1] + pads[3] < kw) return c.bad("window larger than the padded input");
  return Status::ok_status();
}

Status infer_conv(Ctx& c) {
  EGP_RETURN_IF_ERROR(c.need_rank(0, 4));
  if (!c.has_input(1) || !c.constant(1)) {
    return unsupported("non-constant convolution weights on " + c.graph.describe_node(c.index));
  }
  const Shape& x = c.shape(0);
  const Shape& wt = c.shape(1);
  const int64_t group = c.node().attr_int("group", 1);
  if (wt.size() != 4) return c.bad("weights must be 4-D");
  if (group < 1 || x[1] % group != 0 || wt[0] % group != 0 || wt[1] * group != x[1]) {
    return c.bad("weights " + shape_to_string(wt) + " do not match the input channels and group=" + std::to_string(group));
  }
  std::vector<int64_t> kernel = c.node().attr_ints("kernel_shape", {wt[2], wt[3]});
  if (kernel != std::vector<int64_t>{wt[2], wt[3]}) return c.bad("kernel_shape does not match the weights");
  if (c.has_input(2)) {
    if (!c.constant(2)) return unsupported("non-constant convolution bias on " + c.graph.describe_node(c.index));
    if (c.shape(2) != Shape{wt[0]}) return c.bad("bias shape");
  }
  int64_t oh, ow;
  EGP_RETURN_IF_ERROR(infer_window(c, wt[2], wt[3], &oh, &ow));
  c.out(0, {x[0], wt[0], oh, ow});
  return Status::ok_status();
}

Status infer_max_pool(Ctx& c) {
  EGP_RETURN_IF_ERROR(c.need_rank(0, 4));
  const Node& n = c.node();
  std::vector<int64_t> kernel = n.attr_ints("kernel_shape");
  if (kernel.size() != 2 || kernel[0] < 1 || kernel[1] < 1) return c.unsupported_attr("kernel_shape=" + ints_to_string(kernel));
  if (n.attr_int("ceil_mode", 0) != 0) return c.unsupported_attr("ceil_mode=1");
  if (n.outputs.size() > 1 && n.outputs[1] != kNoValue) return c.unsupported_attr("Indices output");
  int64_t oh, ow;
  EGP_RETURN_IF_ERROR(infer_window(c, kernel[0], kernel[1], &oh, &ow));
  const Shape& x = c.shape(0);
  c.out(0, {x[0], x[1], oh, ow});
  return Status::ok_status();
}

Status infer_batch_norm(Ctx& c) {
  const Node& n = c.node();
  if (!c.has_input(0) || c.shape(0).size() < 2 || c.input_count() < 5) return c.bad("BatchNormalization inputs");
  if (n.attr_int("training_mode", 0) != 0) return c.unsupported_attr("training_mode=1");
  const int64_t channels = c.shape(0)[1];
  for (size_t i = 1; i < 5; ++i) {
    if (!c.has_input(i) || c.shape(i) != Shape{channels}) return c.bad("BatchNormalization parameter shapes");
  }
  c.out(0, c.shape(0));
  // Older opsets list running statistics as extra outputs; they only matter in training.
  for (size_t i = 1; i < n.outputs.size(); ++i) c.out(i, {channels});
  return Status::ok_status();
}

Status read_pad_amounts(Ctx& c, std::vector<int64_t>* pads, double* value) {
  const Node& n = c.node();
  *value = 0.0;
  if (c.graph.opset < 11) {
    *pads = n.attr_ints("pads");
    *value = n.attr_float("value", 0.0f);
  } else {
    const TensorData* p = c.constant(1);
    if (!p) return unsupported("non-constant pads input on " + c.graph.describe_node(c.index));
    pads->clear();
    for (int64_t i = 0; i < p->numel(); ++i) pads->push_back(p->as_int(i));
    if (c.has_input(2)) {
      const TensorData* v = c.constant(2);
      if (!v || v->numel() != 1) return unsupported("non-constant pad value on " + c.graph.describe_node(c.index));
      *value = v->as_double(0);
    }
    if (c.has_input(3)) return c.unsupported_attr("axes input");
  }
  return Status::ok_status();
}

Status infer_pad(Ctx& c) {
  const Node& n = c.node();
  std::string mode = n.attr_string("mode", "constant");
  if (mode != "constant") return c.unsupported_attr("mode=" + mode);
  std::vector<int64_t> pads;
  double value;
  EGP_RETURN_IF_ERROR(read_pad_amounts(c, &pads, &value));
  if (value != 0.0) return c.unsupported_attr("constant value " + std::to_string(value) + " (only zero padding)");
  const Shape& x = c.shape(0);
  if (pads.size() != 2 * x.size()) return c.bad("pads has " + std::to_string(pads.size()) + " entries");
  Shape out = x;
  for (int64_t p : pads) {
    if (p > kMaxAmount || p < -kMaxAmount) return c.bad("pad amount out of range");
  }
  for (size_t d = 0; d < x.size(); ++d) {
    out[d] = x[d] + pads[d] + pads[d + x.size()];
    if (out[d] < 0) return c.bad("negative padded size");
  }
  // Normalise to the attribute form so the passes never care about the opset.
  Node& m = c.graph.mutable_node(c.index);
  m.set_ints("pads", pads);
  c.out(0, out, c.in(0).type);
  return Status::ok_status();
}

Status infer_resize(Ctx& c) {
  const Node& n = c.node();
  std::string mode = n.attr_string("mode", "nearest");
  if (mode != "nearest") return c.unsupported_attr("mode=" + mode);
  if (n.attr_string("coordinate_transformation_mode", "") == "tf_crop_and_resize") {
    return c.unsupported_attr("coordinate_transformation_mode=tf_crop_and_resize");
  }
  const Shape& x = c.shape(0);
  // Upsample-9 and Resize-10: (X, scales). Resize-11+: (X, roi, scales, sizes).
  const size_t scales_at = (n.op_type == "Upsample" || c.graph.opset < 11) ? 1 : 2;
  const TensorData* scales = c.has_input(scales_at) ? c.constant(scales_at) : nullptr;
  const TensorData* sizes = c.has_input(3) && scales_at == 2 ? c.constant(3) : nullptr;
  if (c.has_input(scales_at) && !scales) return unsupported("non-constant scales on " + c.graph.describe_node(c.index));
  if (c.has_input(3) && scales_at == 2 && !sizes) return unsupported("non-constant sizes on " + c.graph.describe_node(c.index));
  std::vector<float> scale_values = n.attr_floats("scales");  // Upsample-7 attribute form
  if (scales && scales->numel() > 0) {
    scale_values.clear();
    for (int64_t i = 0; i < scales->numel(); ++i) scale_values.push_back(static_cast<float>(scales->as_double(i)));
  }
  Shape out = x;
  if (sizes && sizes->numel() > 0) {
    if (sizes->numel() != static_cast<int64_t>(x.size())) return c.bad("sizes rank");
    for (size_t d = 0; d < x.size(); ++d) {
      out[d] = sizes->as_int(static_cast<int64_t>(d));
      if (out[d] < 0 || out[d] > kMaxElements) return c.bad("sizes out of range");
    }
  } else {
    if (scale_values.size() != x.size()) return c.bad("scales rank");
    for (size_t d = 0; d < x.size(); ++d) {
      const double size = std::floor(static_cast<double>(x[d]) * scale_values[d]);
      if (!(size >= 0.0 && size <= static_cast<double>(kMaxElements))) return c.bad("scales out of range");
      out[d] = static_cast<int64_t>(size);
    }
  }
  // Keep the resolved output size on the node; the lowering checks it is an integer upsample.
  Node& m = c.graph.mutable_node(c.index);
  m.set_ints("output_size", out);
  c.out(0, out);
  return Status::ok_status();
}

Status infer_reshape(Ctx& c) {
  const TensorData* target = c.constant(1);
  if (!target) return unsupported("non-constant shape input on " + c.graph.describe_node(c.index));
  const Shape& x = c.shape(0);
  const bool allow_zero = c.node().attr_int("allowzero", 0) != 0;
  Shape out(target->numel());
  int infer_at = -1;
  int64_t known = 1;
  for (int64_t i = 0; i < target->numel(); ++i) {
    int64_t d = target->as_int(i);
    if (d == 0 && !allow_zero) {
      if (i >= static_cast<int64_t>(x.size())) return c.bad("reshape copies a missing dimension");
      d = x[i];
    }
    if (d == -1) {
      if (infer_at != -1) return c.bad("two -1 entries in the reshape target");
      infer_at = static_cast<int>(i);
      continue;
    }
    if (d < 0) return c.bad("negative reshape dimension");
    out[i] = d;
    if (__builtin_mul_overflow(known, d, &known)) return c.bad("reshape target overflows");
  }
  const int64_t total = shape_numel(x);
  if (infer_at != -1) {
    if (known == 0 || total % known != 0) return c.bad("cannot infer the -1 reshape dimension");
    out[infer_at] = total / known;
  }
  if (shape_numel(out) != total) return c.bad("reshape to " + shape_to_string(out) + " changes the element count");
  c.out(0, out, c.in(0).type);
  return Status::ok_status();
}

Status infer_concat(Ctx& c) {
  const Shape& first = c.shape(0);
  int64_t axis;
  if (!normalize_axis(c.node().attr_int("axis", 0), static_cast<int64_t>(first.size()), &axis)) return c.bad("axis");
  Shape out = first;
  out[axis] = 0;
  for (size_t i = 0; i < c.input_count(); ++i) {
    if (!c.has_input(i)) return c.bad("empty Concat input");
    const Shape& s = c.shape(i);
    if (s.size() != first.size()) return c.bad("Concat rank mismatch");
    for (size_t d = 0; d < s.size(); ++d) {
      if (static_cast<int64_t>(d) != axis && s[d] != first[d]) return c.bad("Concat shape mismatch");
    }
    out[axis] += s[axis];
  }
  c.out(0, out, c.in(0).type);
  return Status::ok_status();
}

Status infer_transpose(Ctx& c) {
  const Shape& x = c.shape(0);
  std::vector<int64_t> perm = c.node().attr_ints("perm");
  if (perm.empty()) {
    for (size_t d = 0; d < x.size(); ++d) perm.push_back(static_cast<int64_t>(x.size() - 1 - d));
  }
  if (perm.size() != x.size()) return c.bad("perm rank");
  std::vector<int64_t> sorted = perm;
  std::sort(sorted.begin(), sorted.end());
  for (size_t d = 0; d < sorted.size(); ++d) {
    if (sorted[d] != static_cast<int64_t>(d)) return c.bad("perm is not a permutation");
  }
  Shape out(x.size());
  for (size_t d = 0; d < x.size(); ++d) out[d] = x[perm[d]];
  c.graph.mutable_node(c.index).set_ints("perm", perm);
  c.out(0, out, c.in(0).type);
  return Status::ok_status();
}

// `x` without the axes marked in `drop`, or with them as 1 when `keep`.
Shape without_axes(const Shape& x, const std::vector<bool>& drop, bool keep) {
  Shape out;
  for (size_t d = 0; d < x.size(); ++d) {
    if (!drop[d]) {
      out.push_back(x[d]);
    } else if (keep) {
      out.push_back(1);
    }
  }
  return out;
}

Status infer_reduce_sum(Ctx& c) {
  std::vector<int64_t> axes;
  bool present;
  EGP_RETURN_IF_ERROR(read_axes(c.graph, c.index, 1, &axes, &present));
  const Shape& x = c.shape(0);
  const bool keep = c.node().attr_int("keepdims", 1) != 0;
  // Empty axes reduce every axis, unless noop_with_empty_axes asks for identity.
  const bool noop = c.node().attr_int("noop_with_empty_axes", 0) != 0;
  std::vector<bool> reduce(x.size(), axes.empty() && !noop);
  if (!mark_axes(axes, &reduce)) return c.bad("axis");
  c.out(0, without_axes(x, reduce, keep), c.in(0).type);
  return Status::ok_status();
}

Status infer_gather(Ctx& c) {
  const Shape& data = c.shape(0);
  const Shape& indices = c.shape(1);
  int64_t axis;
  if (!normalize_axis(c.node().attr_int("axis", 0), static_cast<int64_t>(data.size()), &axis)) return c.bad("axis");
  Shape out(data.begin(), data.begin() + axis);
  out.insert(out.end(), indices.begin(), indices.end());
  out.insert(out.end(), data.begin() + axis + 1, data.end());
  c.out(0, out, c.in(0).type);
  return Status::ok_status();
}

Status infer_unsqueeze(Ctx& c) {
  std::vector<int64_t> axes;
  bool present;
  EGP_RETURN_IF_ERROR(read_axes(c.graph, c.index, 1, &axes, &present));
  if (!present) return c.bad("Unsqueeze without axes");
  const Shape& x = c.shape(0);
  const int64_t rank = static_cast<int64_t>(x.size() + axes.size());
  std::vector<bool> inserted(rank, false);
  if (!mark_axes(axes, &inserted)) return c.bad("axes");
  // A repeated axis leaves fewer marks than axes.
  if (std::count(inserted.begin(), inserted.end(), true) != static_cast<std::ptrdiff_t>(axes.size())) return c.bad("axes");
  Shape out;
  size_t next = 0;
  for (int64_t d = 0; d < rank; ++d) out.push_back(inserted[d] ? 1 : x[next++]);
  c.out(0, out, c.in(0).type);
  return Status::ok_status();
}

Status infer_squeeze(Ctx& c) {
  std::vector<int64_t> axes;
  bool present;
  EGP_RETURN_IF_ERROR(read_axes(c.graph, c.index, 1, &axes, &present));
  const Shape& x = c.shape(0);
  std::vector<bool> drop(x.size(), false);
  if (!mark_axes(axes, &drop)) return c.bad("axes");
  for (size_t d = 0; d < x.size(); ++d) {
    if (drop[d] && x[d] != 1) return c.bad("axes");
    if (!present) drop[d] = x[d] == 1;
  }
  c.out(0, without_axes(x, drop, false), c.in(0).type);
  return Status::ok_status();
}

// Split-2/11 take the sizes as an attribute, Split-13 as an optional constant input; without
// either the axis is cut into equal parts, one per output.
Status infer_split(Ctx& c) {
  const Node& n = c.node();
  const Shape& x = c.shape(0);
  int64_t axis;
  if (!normalize_axis(n.attr_int("axis", 0), static_cast<int64_t>(x.size()), &axis)) return c.bad("axis");
  std::vector<int64_t> sizes = n.attr_ints("split");
  if (c.has_input(1)) {
    const TensorData* s = c.constant(1);
    if (!s) return unsupported("non-constant split sizes on " + c.graph.describe_node(c.index));
    sizes.clear();
    for (int64_t i = 0; i < s->numel(); ++i) sizes.push_back(s->as_int(i));
  }
  const int64_t parts = static_cast<int64_t>(n.outputs.size());
  if (sizes.empty()) {
    if (parts == 0 || x[axis] % parts != 0) return c.bad("axis does not split into equal parts");
    sizes.assign(parts, x[axis] / parts);
  }
  if (static_cast<int64_t>(sizes.size()) != parts) return c.bad("split sizes do not match the outputs");
  int64_t total = 0;
  for (int64_t s : sizes) {
    if (s < 0 || s > x[axis]) return c.bad("split size out of range");
    total += s;
  }
  if (total != x[axis]) return c.bad("split sizes do not add up to the axis");
  for (size_t i = 0; i < sizes.size(); ++i) {
    Shape out = x;
    out[axis] = sizes[i];
    c.out(i, out, c.in(0).type);
  }
  return Status::ok_status();
}

Status infer_expand(Ctx& c) {
  const TensorData* target = c.constant(1);
  if (!target) return unsupported("non-constant shape input on " + c.graph.describe_node(c.index));
  Shape shape;
  for (int64_t i = 0; i < target->numel(); ++i) {
    const int64_t d = target->as_int(i);
    if (d < 0 || d > kMaxElements) return c.bad("expand dimension out of range");
    shape.push_back(d);
  }
  Shape out;
  if (!broadcast_shapes(c.shape(0), shape, &out)) return c.bad("shape does not broadcast");
  c.out(0, out, c.in(0).type);
  return Status::ok_status();
}

Status infer_flatten(Ctx& c) {
  const Shape& x = c.shape(0);
  int64_t axis = c.node().attr_int("axis", 1);
  if (axis < 0) axis += static_cast<int64_t>(x.size());
  if (axis < 0 || axis > static_cast<int64_t>(x.size())) return c.bad("axis");
  int64_t outer = 1, inner = 1;
  for (int64_t d = 0; d < static_cast<int64_t>(x.size()); ++d) (d < axis ? outer : inner) *= x[d];
  c.out(0, {outer, inner}, c.in(0).type);
  return Status::ok_status();
}

Status infer_binary(Ctx& c) {
  if (!c.has_input(0) || !c.has_input(1)) return c.bad("missing operand");
  if (c.in(0).type != c.in(1).type) return c.bad("operands of different element types");
  Shape out;
  if (!broadcast_shapes(c.shape(0), c.shape(1), &out)) return c.bad("operand shapes do not broadcast");
  c.out(0, out, c.in(0).type);
  return Status::ok_status();
}

// Equal and Where appear in torch's shape arithmetic for expand(); they only ever fold.
Status infer_equal(Ctx& c) {
  EGP_RETURN_IF_ERROR(infer_binary(c));
  c.out(0, c.graph.value(c.node().outputs[0]).shape, ElemType::kBool);
  return Status::ok_status();
}

Status infer_where(Ctx& c) {
  if (c.input_count() != 3 || !c.has_input(1) || !c.has_input(2)) return c.bad("Where needs three inputs");
  if (c.in(1).type != c.in(2).type) return c.bad("Where operands of different element types");
  Shape xy, out;
  if (!broadcast_shapes(c.shape(1), c.shape(2), &xy) || !broadcast_shapes(c.shape(0), xy, &out)) {
    return c.bad("Where operand shapes do not broadcast");
  }
  c.out(0, out, c.in(1).type);
  return Status::ok_status();
}

Status infer_unary(Ctx& c) {
  if (!c.has_input(0)) return c.bad("missing input");
  c.out(0, c.shape(0), c.in(0).type);
  return Status::ok_status();
}

Status infer_constant(Ctx& c) {
  auto it = c.node().attrs.find("value");
  if (it == c.node().attrs.end() || !it->second.t) return c.unsupported_attr("(Constant without a tensor value)");
  c.out(0, it->second.t->dims, it->second.t->type);
  return Status::ok_status();
}

Status infer_constant_of_shape(Ctx& c) {
  const TensorData* dims = c.constant(0);
  if (!dims) return unsupported("non-constant shape input on " + c.graph.describe_node(c.index));
  Shape out;
  for (int64_t i = 0; i < dims->numel(); ++i) out.push_back(dims->as_int(i));
  ElemType type = ElemType::kFloat32;
  auto it = c.node().attrs.find("value");
  if (it != c.node().attrs.end() && it->second.t) type = it->second.t->type;
  c.out(0, out, type);
  return Status::ok_status();
}

Status infer_cast(Ctx& c) {
  ElemType type;
  switch (c.node().attr_int("to", 0)) {
    case 1: type = ElemType::kFloat32; break;
    case 6: type = ElemType::kInt32; break;
    case 7: type = ElemType::kInt64; break;
    case 9: type = ElemType::kBool; break;
    default: return c.unsupported_attr("to=" + std::to_string(c.node().attr_int("to", 0)));
  }
  c.out(0, c.shape(0), type);
  return Status::ok_status();
}

Status infer_slice(Ctx& c) {
  SliceRange range;
  EGP_RETURN_IF_ERROR(resolve_slice(c.graph, c.index, &range));
  c.out(0, range.count, c.in(0).type);
  return Status::ok_status();
}

Status infer_shape(Ctx& c) {
  const int64_t rank = static_cast<int64_t>(c.shape(0).size());
  int64_t start = c.node().attr_int("start", 0), end = c.node().attr_int("end", rank);
  if (start < 0) start += rank;
  if (end < 0) end += rank;
  start = std::clamp<int64_t>(start, 0, rank);
  end = std::clamp<int64_t>(end, start, rank);
  c.out(0, {end - start}, ElemType::kInt64);
  return Status::ok_status();
}

Status infer_global_average_pool(Ctx& c) {
  EGP_RETURN_IF_ERROR(c.need_rank(0, 4));
  const Shape& x = c.shape(0);
  c.out(0, {x[0], x[1], 1, 1});
  return Status::ok_status();
}

// A rule and the number of inputs the operator requires (optional ones are checked by the rule).
struct Rule {
  Status (*infer)(Ctx&);
  size_t required_inputs;
};

const std::map<std::string, Rule>& rules() {
  static const std::map<std::string, Rule> kRules = {
      {"Conv", {infer_conv, 2}},
      {"BatchNormalization", {infer_batch_norm, 5}},
      {"Pad", {infer_pad, 1}},
      {"MaxPool", {infer_max_pool, 1}},
      {"GlobalAveragePool", {infer_global_average_pool, 1}},
      {"Sigmoid", {infer_unary, 1}},
      {"Relu", {infer_unary, 1}},
      {"Identity", {infer_unary, 1}},
      {"Mul", {infer_binary, 2}},
      {"Add", {infer_binary, 2}},
      {"Sub", {infer_binary, 2}},
      {"Div", {infer_binary, 2}},
      {"Equal", {infer_equal, 2}},
      {"Where", {infer_where, 3}},
      {"ReduceSum", {infer_reduce_sum, 1}},
      {"Gather", {infer_gather, 2}},
      {"Constant", {infer_constant, 0}},
      {"ConstantOfShape", {infer_constant_of_shape, 1}},
      {"Concat", {infer_concat, 1}},
      {"Slice", {infer_slice, 1}},
      {"Reshape", {infer_reshape, 2}},
      {"Transpose", {infer_transpose, 1}},
      {"Cast", {infer_cast, 1}},
      {"Shape", {infer_shape, 1}},
      {"Unsqueeze", {infer_unsqueeze, 1}},
      {"Squeeze", {infer_squeeze, 1}},
      {"Upsample", {infer_resize, 1}},
      {"Resize", {infer_resize, 1}},
      {"Flatten", {infer_flatten, 1}},
      {"Split", {infer_split, 1}},
      {"Expand", {infer_expand, 2}},
  };
  return kRules;
}

}  // namespace

Status infer_node(Graph& graph, int index) {
  const Node& node = graph.node(index);
  if (node.domain != Domain::kOnnx) return Status::ok_status();  // egp ops carry their shapes
  auto rule = rules().find(node.op_type);
  if (rule == rules().end()) {
    return unsupported("ONNX op " + node.op_type + " is not supported: " + graph.describe_node(index));
  }
  for (ValueId in : node.inputs) {
    if (in != kNoValue && !graph.value(in).has_shape) {
      return unsupported("input " + graph.describe_value(in) + " has no static shape: " + graph.describe_node(index));
    }
  }
  Ctx ctx{graph, index};
  // Rules index their required inputs directly: a malformed node must not get that far.
  for (size_t i = 0; i < rule->second.required_inputs; ++i) {
    if (!ctx.has_input(i)) return ctx.bad("missing required input " + std::to_string(i));
  }
  EGP_RETURN_IF_ERROR(rule->second.infer(ctx));
  for (ValueId out : node.outputs) {
    if (out == kNoValue) continue;
    const int64_t n = shape_numel(graph.value(out).shape);
    if (n < 0 || n > kMaxElements) {
      return invalid_model("output " + graph.describe_value(out) + " is empty-dimensioned or huge: " + graph.describe_node(index));
    }
  }

  bool all_constant = node.op_type == "Shape";
  if (!all_constant) {
    all_constant = true;
    for (ValueId in : node.inputs) {
      if (in != kNoValue && !graph.value(in).is_constant()) all_constant = false;
    }
  }
  if (all_constant && is_evaluable(node) && node.outputs.size() == 1 && node.outputs[0] != kNoValue &&
      shape_numel(graph.value(node.outputs[0]).shape) <= kMaxFoldElements) {
    std::vector<TensorData> results;
    EGP_RETURN_IF_ERROR(evaluate_node(graph, index, &results));
    Value& out = graph.mutable_value(node.outputs[0]);
    out.type = results[0].type;
    out.shape = results[0].dims;
    out.has_shape = true;
    out.data = std::make_shared<const TensorData>(std::move(results[0]));
  }
  return Status::ok_status();
}

Status infer_graph(Graph& graph) {
  for (int n = 0; n < graph.node_count(); ++n) {
    if (graph.node(n).dead) continue;
    EGP_RETURN_IF_ERROR(infer_node(graph, n));
  }
  return Status::ok_status();
}

}  // namespace egp::convert

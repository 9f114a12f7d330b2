// Translation head merge. Per level the export computes
//   Concat(axis=2)(Reshape[1,M,2](Transpose(pw_xy(dw_xy(f)))), Reshape[1,M,1](Transpose(pw_z(dw_z(f)))))
// i.e. two SeparableConvBlocks on the same feature f whose outputs are interleaved per anchor as
// [dx, dy, tz]. (Any layout ops that leave the conv's NHWC bytes in place may stand for the
// Transpose + Reshape: a 5-D view permuted, flatten then transpose, see match_branch.) This pass makes that ONE pointwise conv whose output channels are already in
// the interleaved order, so translation_raw can be written directly by a single conv per level.
//
// The xy and z blocks have their own depthwise weights, so the pointwise inputs differ. The two
// depthwise convs become one DepthwiseConv2D with multiplier 2 and blocked output channels
// (channel c is dw_xy's channel c, C + c is dw_z's), which the runtime runs as two XNNPACK
// depthwise operators each writing its half of every pixel (a grouped conv with two outputs per
// group would run as a per-group GEMM, ~10x slower). The merged pointwise reads those 2C channels
// with zero weights where a row belongs to the other block. When the pointwise convs already share
// their input (or the depthwise weights are identical) no merged depthwise is needed.
#include <algorithm>
#include <vector>

#include "converter/passes/passes.h"
#include "converter/passes/pattern_utils.h"
#include "converter/passes/strided_view.h"

namespace egp::convert {
namespace {

struct Branch {
  int reshape, transpose, pointwise, depthwise = -1;  // reshape: next to the concat, transpose: next to the conv
  std::vector<int> movement;  // every layout op between the conv and the concat
  int64_t k;  // components per anchor
};

bool keeps_every_element(const Node& n) {
  return n.is_onnx("Transpose") || n.is_onnx("Reshape") || n.is_onnx("Flatten") || n.is_onnx("Squeeze") ||
         n.is_onnx("Unsqueeze") || n.is_onnx("Identity");
}

bool is_pointwise(const Graph& graph, const Node& n) {
  return n.is_egp(egp_op::kConv2D) && n.activation() == Activation::kNone && n.attr_ints("kernel") == std::vector<int64_t>{1, 1} &&
         n.attr_ints("strides") == std::vector<int64_t>{1, 1} && n.attr_ints("pads") == std::vector<int64_t>{0, 0, 0, 0} &&
         n.attr_int("groups", 1) == 1 && graph.value(n.outputs[0]).shape.size() == 4;
}

bool same_constant(const Graph& graph, ValueId a, ValueId b) {
  if (a == b) return true;
  if (a == kNoValue || b == kNoValue) return false;
  const TensorData& x = *graph.value(a).data;
  const TensorData& y = *graph.value(b).data;
  return x.dims == y.dims && x.floats == y.floats;
}

ValueId optional_input(const Node& n, size_t i) { return i < n.inputs.size() ? n.inputs[i] : kNoValue; }

// value <- layout ops <- pointwise conv, each link read only by the next, where the layout ops
// leave the conv's stored (NHWC) bytes as they are: value [1,M,k] is then the conv output
// permuted to NHWC and cut per anchor, however the export spelled that (permute then view, a
// 5-D view permuted, flatten then transpose, ...).
bool match_branch(const Graph& graph, ValueId value, int concat, Branch* b) {
  const Shape& r = graph.value(value).shape;
  if (r.size() != 3 || r[0] != 1) return false;
  b->k = r[2];
  int consumer = concat;
  ValueId v = value;
  int p = graph.producer(v);
  while (p >= 0 && keeps_every_element(graph.node(p)) && sole_consumer(graph, v) == consumer) {
    b->movement.insert(b->movement.begin(), p);
    consumer = p;
    v = graph.node(p).inputs[0];
    p = graph.producer(v);
  }
  if (b->movement.empty() || p < 0 || sole_consumer(graph, v) != consumer || !is_pointwise(graph, graph.node(p))) return false;
  b->pointwise = p;
  b->transpose = b->movement.front();
  b->reshape = b->movement.back();
  StridedView view = whole_value(graph, v);
  for (int m : b->movement) {
    const Node& n = graph.node(m);
    if (n.is_onnx("Transpose")) {
      view = transpose_view(view, n.attr_ints("perm"));
    } else if (!reshape_view(view, graph.value(n.outputs[0]).shape, &view)) {
      return false;
    }
  }
  Value flat;
  flat.shape = r;
  const int64_t channels = graph.value(v).shape[1];
  return is_stored_order(graph, view, stored_strides(flat)) && b->k > 0 && channels % b->k == 0;
}

// Depthwise producers of every branch's pointwise input: same input, same window, no activation.
bool match_depthwise(const Graph& graph, std::vector<Branch>* branches) {
  for (Branch& b : *branches) {
    const ValueId in = graph.node(b.pointwise).inputs[0];
    b.depthwise = producer_if_egp(graph, in, egp_op::kDepthwiseConv2D);
    if (b.depthwise < 0 || sole_consumer(graph, in) != b.pointwise) return false;
    const Node& d = graph.node(b.depthwise);
    const Node& d0 = graph.node((*branches)[0].depthwise);
    if (d.activation() != Activation::kNone || d.inputs[0] != d0.inputs[0] || d.attr_ints("kernel") != d0.attr_ints("kernel") ||
        d.attr_ints("strides") != d0.attr_ints("strides") || d.attr_ints("pads") != d0.attr_ints("pads")) {
      return false;
    }
  }
  return true;
}

ValueId add_activation_value(Graph& graph, const std::string& hint, Shape shape) {
  Value v;
  v.name = graph.unique_value_name(hint);
  v.shape = std::move(shape);
  v.has_shape = true;
  return graph.add_value(std::move(v));
}

Node make_conv(const char* type, const std::string& name, std::vector<ValueId> inputs, ValueId output,
               std::vector<int64_t> kernel, std::vector<int64_t> strides, std::vector<int64_t> pads) {
  Node n;
  n.name = name;
  n.op_type = type;
  n.domain = Domain::kEgp;
  n.inputs = std::move(inputs);
  n.outputs = {output};
  n.set_ints("kernel", std::move(kernel));
  n.set_ints("strides", std::move(strides));
  n.set_ints("pads", std::move(pads));
  n.set_activation(Activation::kNone);
  return n;
}

// The branches' depthwise convs as one with multiplier J, blocked: output channel j*C + c is
// branch j's depthwise channel c. Returns its output value.
ValueId add_merged_depthwise(Graph& graph, const std::vector<Branch>& branches, int64_t channels) {
  const int64_t parts = static_cast<int64_t>(branches.size());
  const Node& d0 = graph.node(branches[0].depthwise);
  const std::vector<int64_t> kernel = d0.attr_ints("kernel");
  const int64_t taps = kernel[0] * kernel[1];
  std::vector<float> w(channels * parts * taps, 0.0f);
  std::vector<float> b(channels * parts, 0.0f);
  bool any_bias = false;
  for (int64_t j = 0; j < parts; ++j) {
    const Node& d = graph.node(branches[j].depthwise);
    const TensorData& dw = *graph.value(d.inputs[1]).data;  // [C,1,kh,kw]
    std::copy_n(dw.floats.begin(), channels * taps, w.begin() + j * channels * taps);
    const ValueId bias = optional_input(d, 2);
    if (bias != kNoValue) std::copy_n(graph.value(bias).data->floats.begin(), channels, b.begin() + j * channels);
    any_bias |= bias != kNoValue;
  }
  const Shape d_out = graph.value(d0.outputs[0]).shape;  // copied: add_constant grows the value table
  const std::string name = d0.name, hint = graph.value(d0.outputs[0]).name + "_merged";
  const std::string wname = graph.value(d0.inputs[1]).name + "_merged";
  const std::vector<int64_t> strides = d0.attr_ints("strides"), pads = d0.attr_ints("pads");
  std::vector<ValueId> inputs = {
      d0.inputs[0], graph.add_constant(wname, TensorData::from_floats({channels * parts, 1, kernel[0], kernel[1]}, std::move(w)))};
  if (any_bias) inputs.push_back(graph.add_constant(wname + "_bias", TensorData::from_floats({channels * parts}, std::move(b))));
  const ValueId out = add_activation_value(graph, hint, {1, channels * parts, d_out[2], d_out[3]});
  Node n = make_conv(egp_op::kDepthwiseConv2D, name, std::move(inputs), out, kernel, strides, pads);
  n.set_int("multiplier", parts);
  graph.add_node(std::move(n));
  return out;
}

// The branches' pointwise convs as one: output row a*K + off_j + k is branch j's row a*k_j + k,
// reading column c (shared input) or j*C + c (merged depthwise output). Returns its output.
ValueId add_merged_pointwise(Graph& graph, const std::vector<Branch>& branches, ValueId input, bool merged_depthwise,
                             int64_t channels, int64_t anchors) {
  const int64_t parts = static_cast<int64_t>(branches.size());
  int64_t total_k = 0;
  std::vector<int64_t> k_offset;
  for (const Branch& b : branches) {
    k_offset.push_back(total_k);
    total_k += b.k;
  }
  const int64_t in_channels = merged_depthwise ? channels * parts : channels;
  const int64_t out_channels = anchors * total_k;
  std::vector<float> w(out_channels * in_channels, 0.0f);
  std::vector<float> b(out_channels, 0.0f);
  for (int64_t j = 0; j < parts; ++j) {
    const Node& p = graph.node(branches[j].pointwise);
    const TensorData& pw = *graph.value(p.inputs[1]).data;  // [A*k_j, C, 1, 1]
    const ValueId bias = optional_input(p, 2);
    const int64_t kj = branches[j].k;
    for (int64_t a = 0; a < anchors; ++a) {
      for (int64_t k = 0; k < kj; ++k) {
        const int64_t row = a * total_k + k_offset[j] + k;
        const int64_t src = a * kj + k;
        const int64_t column = merged_depthwise ? j * channels : 0;
        for (int64_t c = 0; c < channels; ++c) w[row * in_channels + column + c] = pw.floats[src * channels + c];
        if (bias != kNoValue) b[row] = graph.value(bias).data->floats[src];
      }
    }
  }
  const Node& p0 = graph.node(branches[0].pointwise);
  const Shape p_out = graph.value(p0.outputs[0]).shape;
  const std::string name = p0.name, hint = graph.value(p0.outputs[0]).name + "_merged";
  const std::string wname = graph.value(p0.inputs[1]).name + "_merged";
  std::vector<ValueId> inputs = {input,
                                 graph.add_constant(wname, TensorData::from_floats({out_channels, in_channels, 1, 1}, std::move(w))),
                                 graph.add_constant(wname + "_bias", TensorData::from_floats({out_channels}, std::move(b)))};
  const ValueId out = add_activation_value(graph, hint, {1, out_channels, p_out[2], p_out[3]});
  Node n = make_conv(egp_op::kConv2D, name, std::move(inputs), out, {1, 1}, {1, 1}, {0, 0, 0, 0});
  n.set_int("groups", 1);
  graph.add_node(std::move(n));
  return out;
}

// Transpose[0,2,3,1] + Reshape to the Concat's shape, writing the Concat's output value.
void add_flatten(Graph& graph, const std::vector<Branch>& branches, ValueId merged, ValueId concat_out) {
  const Shape m = graph.value(merged).shape;
  Node transpose;
  transpose.name = graph.node(branches[0].transpose).name;
  transpose.op_type = "Transpose";
  transpose.set_ints("perm", {0, 2, 3, 1});
  transpose.inputs = {merged};
  transpose.outputs = {add_activation_value(graph, graph.value(merged).name + "_nhwc", {m[0], m[2], m[3], m[1]})};
  Node reshape;
  reshape.name = graph.node(branches[0].reshape).name;
  reshape.op_type = "Reshape";
  reshape.inputs = {transpose.outputs[0],
                    graph.add_constant(reshape.name + "_shape", TensorData::from_ints({3}, graph.value(concat_out).shape))};
  reshape.outputs = {concat_out};
  graph.add_node(std::move(transpose));
  graph.add_node(std::move(reshape));
}

}  // namespace

Status merge_translation_head(Graph& graph) {
  for (int cat = 0; cat < graph.node_count(); ++cat) {
    const Node& concat = graph.node(cat);
    if (concat.dead || !concat.is_onnx("Concat") || concat.inputs.size() < 2) continue;
    const Shape& out_shape = graph.value(concat.outputs[0]).shape;
    if (out_shape.size() != 3 || (concat.attr_int("axis", 0) != 2 && concat.attr_int("axis", 0) != -1)) continue;

    std::vector<Branch> branches(concat.inputs.size());
    bool ok = true;
    for (size_t j = 0; j < branches.size() && ok; ++j) ok = match_branch(graph, concat.inputs[j], cat, &branches[j]);
    if (!ok) continue;
    const Shape pw_shape = graph.value(graph.node(branches[0].pointwise).outputs[0]).shape;
    const int64_t anchors = pw_shape[1] / branches[0].k;
    for (const Branch& b : branches) {
      const Shape& s = graph.value(graph.node(b.pointwise).outputs[0]).shape;
      ok &= s[2] == pw_shape[2] && s[3] == pw_shape[3] && s[1] == anchors * b.k;
    }
    if (!ok) continue;

    // How the pointwise inputs come together: one shared value, identical depthwise convs (keep
    // the first), or different ones (one depthwise with a multiplier).
    const ValueId first_in = graph.node(branches[0].pointwise).inputs[0];
    bool shared = true;
    for (const Branch& b : branches) shared &= graph.node(b.pointwise).inputs[0] == first_in;
    bool merge_depthwise = false;
    if (!shared) {
      if (!match_depthwise(graph, &branches)) continue;
      const Node& d0 = graph.node(branches[0].depthwise);
      for (const Branch& b : branches) {
        const Node& d = graph.node(b.depthwise);
        merge_depthwise |= !same_constant(graph, d.inputs[1], d0.inputs[1]) ||
                           !same_constant(graph, optional_input(d, 2), optional_input(d0, 2));
      }
    }
    const int64_t channels = graph.value(first_in).shape[1];
    const ValueId concat_out = concat.outputs[0];
    for (const Branch& b : branches) {
      for (int m : b.movement) graph.kill_node(m);
      graph.kill_node(b.pointwise);
      if (merge_depthwise || (!shared && b.depthwise != branches[0].depthwise)) graph.kill_node(b.depthwise);
    }
    graph.kill_node(cat);
    // Killed nodes stay readable until the pipeline compacts the graph.
    const ValueId merged_in = merge_depthwise ? add_merged_depthwise(graph, branches, channels) : first_in;
    const ValueId merged = add_merged_pointwise(graph, branches, merged_in, merge_depthwise, channels, anchors);
    add_flatten(graph, branches, merged, concat_out);
  }
  return Status::ok_status();
}

}  // namespace egp::convert

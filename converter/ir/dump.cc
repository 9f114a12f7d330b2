#include "converter/ir/dump.h"

#include <cstdio>

namespace egp::convert {
namespace {

std::string ints(const std::vector<int64_t>& v, char sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) s += sep;
    s += std::to_string(v[i]);
  }
  return s;
}

std::string tensor_text(const Graph& graph, ValueId id) {
  if (id == kNoValue) return "-";
  const Value& v = graph.value(id);
  std::string s = v.name + " " + shape_to_string(v.shape);
  if (v.view_of != kNoValue) s += " (view of " + graph.value(v.view_of).name + " @" + std::to_string(v.view_offset) + ")";
  return s;
}

std::string params_text(const Graph& graph, const Node& node) {
  std::string s;
  if (node.has_attr("kernel")) s += " k" + ints(node.attr_ints("kernel"), 'x');
  if (node.has_attr("strides")) s += " s" + ints(node.attr_ints("strides"), 'x');
  if (node.has_attr("pads")) s += " pad(" + ints(node.attr_ints("pads"), ',') + ")";
  if (node.attr_int("groups", 1) != 1) s += " groups=" + std::to_string(node.attr_int("groups", 1));
  if (node.attr_int("multiplier", 1) != 1) s += " multiplier=" + std::to_string(node.attr_int("multiplier", 1));
  if (node.is_egp(egp_op::kMaxPool2D)) {
    s += node.attr_int("pad_value", 0) == static_cast<int64_t>(PadValue::kZero) ? " pad_value=ZERO" : " pad_value=NEG_INF";
  }
  if (node.is_egp(egp_op::kUpsample)) s += " scale=" + std::to_string(node.attr_int("scale", 2));
  if (node.is_egp(egp_op::kWeightedSum)) {
    static const char* kTransforms[] = {"id", "up2x", "pool3x3s2"};
    s += " w=[";
    const std::vector<float> w = node.attr_floats("weights");
    const std::vector<int64_t> t = node.attr_ints("transforms");
    for (size_t i = 0; i < w.size(); ++i) {
      char buf[48];
      std::snprintf(buf, sizeof(buf), "%s%.6g:%s", i ? "," : "", w[i], kTransforms[t[i] >= 0 && t[i] < 3 ? t[i] : 0]);
      s += buf;
    }
    s += "]";
  }
  if (node.is_egp(egp_op::kCopy)) {
    for (const CopyPieceAttr& p : decode_copy_pieces(node.attr_ints("pieces"))) {
      s += " [in" + std::to_string(p.input) + " " + shape_to_string(p.dims) + " @" + std::to_string(p.src_offset) + " s" +
           ints(p.src_strides, ',') + " -> @" + std::to_string(p.dst_offset) + " s" + ints(p.dst_strides, ',') + "]";
    }
  }
  if (node.has_attr("activation")) s += std::string(" act=") + activation_name(node.activation());
  if (node.is_egp_conv()) {
    s += " w=" + shape_to_string(graph.value(node.inputs[1]).shape);
    if (node.inputs.size() > 2 && node.inputs[2] != kNoValue) s += " b=" + shape_to_string(graph.value(node.inputs[2]).shape);
  }
  return s;
}

}  // namespace

std::map<std::string, int> count_ops(const Graph& graph) {
  std::map<std::string, int> counts;
  for (int n = 0; n < graph.node_count(); ++n) {
    const Node& node = graph.node(n);
    if (node.dead) continue;
    ++counts[node.domain == Domain::kEgp ? node.op_type : "onnx." + node.op_type];
  }
  return counts;
}

std::string format_op_counts(const std::map<std::string, int>& counts) {
  std::string s;
  for (const auto& [type, count] : counts) {
    if (!s.empty()) s += ", ";
    s += type + " " + std::to_string(count);
  }
  return s;
}

std::string dump_graph(const Graph& graph) {
  const std::map<std::string, int> counts = count_ops(graph);
  int total = 0;
  for (const auto& c : counts) total += c.second;
  std::string s = "graph: " + std::to_string(total) + " ops, layout " + (graph.nhwc ? "NHWC" : "NCHW") + "\n";
  s += "op counts: " + format_op_counts(counts) + "\n";
  // Which path wrote each output: the fast head layout, the general data movement, or its op.
  for (ValueId out : graph.outputs) {
    auto it = graph.output_paths.find(out);
    const int p = graph.producer(out);
    std::string path = it != graph.output_paths.end() ? it->second
                       : p >= 0 ? "written by " + graph.node(p).op_type + " '" + graph.node(p).name + "'"
                                : "not written by an op";
    s += "output " + graph.value(out).name + ": " + path + "\n";
  }
  int index = 0;
  for (int n = 0; n < graph.node_count(); ++n) {
    const Node& node = graph.node(n);
    if (node.dead) continue;
    char head[96];
    std::snprintf(head, sizeof(head), "%4d %-16s ", index++, node.domain == Domain::kEgp ? node.op_type.c_str()
                                                                                        : ("onnx." + node.op_type).c_str());
    s += head + node.name + "\n       in:";
    bool first = true;
    for (ValueId in : node.inputs) {
      if (in != kNoValue && graph.value(in).is_constant()) continue;
      s += (first ? " " : ", ") + tensor_text(graph, in);
      first = false;
    }
    s += "  out:";
    for (ValueId out : node.outputs) s += " " + tensor_text(graph, out);
    s += params_text(graph, node) + "\n";
  }
  return s;
}

}  // namespace egp::convert

#include "converter/passes/pattern_utils.h"

#include <algorithm>

namespace egp::convert {

int sole_consumer(const Graph& graph, ValueId id) {
  if (graph.is_graph_output(id)) return -1;
  const std::vector<int>& uses = graph.consumers(id);
  if (uses.empty()) return -1;
  for (int n : uses) {
    if (n != uses[0]) return -1;
  }
  return uses[0];
}

int producer_if_egp(const Graph& graph, ValueId id, const char* egp_type) {
  int p = graph.producer(id);
  return p >= 0 && graph.node(p).is_egp(egp_type) ? p : -1;
}

int producer_if_onnx(const Graph& graph, ValueId id, const char* onnx_type) {
  int p = graph.producer(id);
  return p >= 0 && graph.node(p).is_onnx(onnx_type) ? p : -1;
}

bool spatial_zero_pad(const Graph& graph, const Node& pad, std::array<int64_t, 4>* tlbr) {
  if (!pad.is_onnx("Pad") || pad.inputs.empty()) return false;
  const Value& in = graph.value(pad.inputs[0]);
  std::vector<int64_t> p = pad.attr_ints("pads");
  if (in.shape.size() != 4 || p.size() != 8) return false;
  // ONNX order: [n, c, h, w] begins, then [n, c, h, w] ends.
  if (p[0] || p[1] || p[4] || p[5]) return false;
  if (std::min({p[2], p[3], p[6], p[7]}) < 0) return false;
  *tlbr = {p[2], p[3], p[6], p[7]};
  return true;
}

void fold_zero_pad_into(Graph& graph, bool (*takes)(const Node& consumer), void (*finish)(Node& consumer)) {
  for (int n = 0; n < graph.node_count(); ++n) {
    std::array<int64_t, 4> tlbr;
    if (graph.node(n).dead || !spatial_zero_pad(graph, graph.node(n), &tlbr)) continue;
    const ValueId padded = graph.node(n).outputs[0];
    const ValueId source = graph.node(n).inputs[0];
    const std::vector<int> uses = graph.consumers(padded);
    for (int user : uses) {
      const Node& u = graph.node(user);
      if (u.inputs[0] != padded || !takes(u)) continue;
      std::vector<int64_t> pads = u.attr_ints("pads", {0, 0, 0, 0});
      for (int i = 0; i < 4; ++i) pads[i] += tlbr[i];
      Node& folded = graph.mutable_node(user);
      folded.set_ints("pads", pads);
      if (finish) finish(folded);
      folded.inputs[0] = source;
    }
    if (graph.consumers(padded).empty() && !graph.is_graph_output(padded)) graph.kill_node(n);
  }
}

bool scalar_constant(const Graph& graph, ValueId id, float* value) {
  const Value& v = graph.value(id);
  if (!v.is_constant() || v.data->type != ElemType::kFloat32 || v.data->numel() != 1) return false;
  *value = v.data->floats[0];
  return true;
}

std::array<int64_t, 2> same_padding(int64_t size, int64_t kernel, int64_t stride) {
  int64_t out = (size + stride - 1) / stride;
  int64_t total = std::max<int64_t>((out - 1) * stride - size + kernel, 0);
  return {total / 2, total - total / 2};
}

const std::string& first_name(const Graph& graph, std::initializer_list<int> nodes) {
  int first = *std::min_element(nodes.begin(), nodes.end());
  return graph.node(first).name;
}

}  // namespace egp::convert

// Zero Pad -> MaxPool folding. F.pad + MaxPool pads with zeros, not the -inf an ONNX MaxPool pad
// means (this is the Pad+MaxPool fusion ONNX Runtime gets wrong), so the result is a MaxPool2D
// with pad_value ZERO. A pool that already has -inf padding of its own cannot take zeros as well
// and is left alone.
#include "converter/passes/passes.h"
#include "converter/passes/pattern_utils.h"

namespace egp::convert {

Status fold_pad_into_max_pool(Graph& graph) {
  for (int n = 0; n < graph.node_count(); ++n) {
    std::array<int64_t, 4> tlbr;
    if (graph.node(n).dead || !spatial_zero_pad(graph, graph.node(n), &tlbr)) continue;
    const ValueId padded = graph.node(n).outputs[0];
    const ValueId source = graph.node(n).inputs[0];
    const std::vector<int> uses = graph.consumers(padded);
    for (int user : uses) {
      const Node& u = graph.node(user);
      if (!u.is_egp(egp_op::kMaxPool2D)) continue;
      std::vector<int64_t> pads = u.attr_ints("pads", {0, 0, 0, 0});
      const bool own_pads = pads != std::vector<int64_t>{0, 0, 0, 0};
      if (own_pads && u.attr_int("pad_value", 0) != static_cast<int64_t>(PadValue::kZero)) continue;
      Node& pool = graph.mutable_node(user);
      for (int i = 0; i < 4; ++i) pads[i] += tlbr[i];
      pool.set_ints("pads", pads);
      pool.set_int("pad_value", static_cast<int64_t>(PadValue::kZero));
      pool.inputs[0] = source;
    }
    if (graph.consumers(padded).empty() && !graph.is_graph_output(padded)) graph.kill_node(n);
  }
  return Status::ok_status();
}

}  // namespace egp::convert

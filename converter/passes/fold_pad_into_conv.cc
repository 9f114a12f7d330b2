// Zero Pad -> conv folding. The network pads every conv with F.pad(x, ..., value=0) instead of the
// conv's own padding; zero padding is exactly what a conv's explicit pads mean, so the amounts
// move into (top, left, bottom, right) of each consuming Conv2D/DepthwiseConv2D.
#include "converter/passes/passes.h"
#include "converter/passes/pattern_utils.h"

namespace egp::convert {

Status fold_pad_into_conv(Graph& graph) {
  for (int n = 0; n < graph.node_count(); ++n) {
    std::array<int64_t, 4> tlbr;
    if (graph.node(n).dead || !spatial_zero_pad(graph, graph.node(n), &tlbr)) continue;
    const ValueId padded = graph.node(n).outputs[0];
    const ValueId source = graph.node(n).inputs[0];
    const std::vector<int> uses = graph.consumers(padded);
    for (int user : uses) {
      const Node& u = graph.node(user);
      if (!u.is_egp_conv() || u.inputs[0] != padded) continue;
      Node& conv = graph.mutable_node(user);
      std::vector<int64_t> pads = conv.attr_ints("pads", {0, 0, 0, 0});
      for (int i = 0; i < 4; ++i) pads[i] += tlbr[i];
      conv.set_ints("pads", pads);
      conv.inputs[0] = source;
    }
    if (graph.consumers(padded).empty() && !graph.is_graph_output(padded)) graph.kill_node(n);
  }
  return Status::ok_status();
}

}  // namespace egp::convert

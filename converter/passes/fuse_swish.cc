// Swish fusion: the export spells swish as Mul(x, Sigmoid(x)). When x comes from a conv that
// nothing else reads, the conv gets activation SWISH and writes the Mul's output; otherwise the
// pair becomes one standalone Swish op.
#include "converter/passes/passes.h"
#include "converter/passes/pattern_utils.h"

namespace egp::convert {

Status fuse_swish(Graph& graph) {
  for (int s = 0; s < graph.node_count(); ++s) {
    const Node& sig = graph.node(s);
    if (sig.dead || !sig.is_onnx("Sigmoid")) continue;
    const ValueId x = sig.inputs[0];
    const int m = sole_consumer(graph, sig.outputs[0]);
    if (m < 0) continue;
    const Node& mul = graph.node(m);
    if (!mul.is_onnx("Mul") || mul.inputs.size() != 2) continue;
    const bool matches = (mul.inputs[0] == x && mul.inputs[1] == sig.outputs[0]) ||
                         (mul.inputs[1] == x && mul.inputs[0] == sig.outputs[0]);
    if (!matches) continue;
    const ValueId out = mul.outputs[0];

    const int p = graph.producer(x);
    bool conv_only_feeds_swish = p >= 0 && graph.node(p).is_egp_conv() &&
                                 graph.node(p).activation() == Activation::kNone && !graph.is_graph_output(x);
    if (conv_only_feeds_swish) {
      for (int user : graph.consumers(x)) conv_only_feeds_swish &= user == s || user == m;
    }
    if (conv_only_feeds_swish) {
      Node& conv = graph.mutable_node(p);
      conv.set_activation(Activation::kSwish);
      conv.outputs[0] = out;
      graph.kill_node(s);
      graph.kill_node(m);
      continue;
    }
    Node swish;
    swish.name = first_name(graph, {s, m});
    swish.op_type = egp_op::kSwish;
    swish.domain = Domain::kEgp;
    swish.inputs = {x};
    swish.outputs = {out};
    graph.kill_node(s);
    graph.mutable_node(m) = std::move(swish);
  }
  return Status::ok_status();
}

}  // namespace egp::convert

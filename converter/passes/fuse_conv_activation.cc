// Conv + activation fusion: a Sigmoid (the SE gate) or Relu that is the only reader of a conv's
// output becomes the conv's fused activation.
#include "converter/passes/passes.h"
#include "converter/passes/pattern_utils.h"

namespace egp::convert {

Status fuse_conv_activation(Graph& graph) {
  for (int a = 0; a < graph.node_count(); ++a) {
    const Node& act = graph.node(a);
    if (act.dead || !(act.is_onnx("Sigmoid") || act.is_onnx("Relu"))) continue;
    const ValueId x = act.inputs[0];
    const int p = graph.producer(x);
    if (p < 0 || !graph.node(p).is_egp_conv() || graph.node(p).activation() != Activation::kNone) continue;
    if (sole_consumer(graph, x) != a) continue;
    const Activation fused = act.is_onnx("Sigmoid") ? Activation::kSigmoid : Activation::kRelu;
    const ValueId out = act.outputs[0];
    Node& conv = graph.mutable_node(p);
    conv.set_activation(fused);
    conv.outputs[0] = out;
    graph.kill_node(a);
  }
  return Status::ok_status();
}

}  // namespace egp::convert

// Identity removal. torch emits Identity for parameters it deduplicated and around graph outputs;
// an all-zero Pad (the k1 convs' F.pad) is an identity too.
#include <algorithm>

#include "converter/passes/passes.h"

namespace egp::convert {
namespace {

bool is_identity(const Node& node) {
  if (node.is_onnx("Identity")) return true;
  if (!node.is_onnx("Pad")) return false;
  std::vector<int64_t> pads = node.attr_ints("pads");
  return !pads.empty() && std::all_of(pads.begin(), pads.end(), [](int64_t p) { return p == 0; });
}

}  // namespace

Status remove_identity(Graph& graph) {
  for (int n = 0; n < graph.node_count(); ++n) {
    const Node& node = graph.node(n);
    if (node.dead || !is_identity(node) || node.inputs.empty() || node.outputs.empty()) continue;
    const ValueId in = node.inputs[0];
    const ValueId out = node.outputs[0];
    if (!graph.is_graph_output(out)) {
      graph.replace_uses(out, in);
      graph.kill_node(n);
      continue;
    }
    // The output name must survive: let the producer of `in` write `out` directly.
    const int producer = graph.producer(in);
    if (producer < 0 || graph.is_graph_output(in)) continue;  // keep it; emission reports it
    graph.replace_uses(in, out);
    Node& p = graph.mutable_node(producer);
    std::replace(p.outputs.begin(), p.outputs.end(), in, out);
    graph.kill_node(n);
  }
  return Status::ok_status();
}

}  // namespace egp::convert

// Validation before the relayout: every op left must be an egp op. Reported here, while shapes
// are still the ONNX ones, so the message matches what the user sees in the ONNX graph.
#include "converter/passes/passes.h"

namespace egp::convert {

Status check_lowered(Graph& graph) {
  for (int n = 0; n < graph.node_count(); ++n) {
    const Node& node = graph.node(n);
    if (node.dead || node.domain == Domain::kEgp) continue;
    return unsupported("ONNX op " + node.op_type + " has no egp equivalent in this context: " + graph.describe_node(n));
  }
  return Status::ok_status();
}

}  // namespace egp::convert

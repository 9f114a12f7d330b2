// Constant folding. The front end evaluates constant subgraphs while it infers shapes (so Pad and
// Reshape see their amounts); this pass removes those nodes, leaving their outputs as plain
// constants, and evaluates whatever earlier rewrites made constant.
#include "converter/onnx/constant_eval.h"
#include "converter/onnx/shape_inference.h"
#include "converter/passes/passes.h"

namespace egp::convert {

Status fold_constants(Graph& graph) {
  for (int n = 0; n < graph.node_count(); ++n) {
    const Node& node = graph.node(n);
    if (node.dead || node.domain != Domain::kOnnx || node.outputs.empty()) continue;
    bool folded = true;
    for (ValueId out : node.outputs) {
      if (out != kNoValue && !graph.value(out).is_constant()) folded = false;
    }
    if (!folded && is_evaluable(node)) {
      // infer_node evaluates when every input is constant.
      EGP_RETURN_IF_ERROR(infer_node(graph, n));
      folded = graph.value(node.outputs[0]).is_constant();
    }
    if (folded) graph.kill_node(n);
  }
  return Status::ok_status();
}

}  // namespace egp::convert

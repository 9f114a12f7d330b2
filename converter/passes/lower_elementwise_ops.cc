// Lowers the elementwise ops left after fusion: residual Adds, SE-gate Muls and any standalone
// Sigmoid. egp Add needs equal shapes; egp Mul takes a [1,C,H,W] tensor times the same shape or a
// [1,C,1,1] channel scale, always with the full tensor first. Anything else is left in ONNX form
// for the emitter to report.
#include <utility>

#include "converter/passes/passes.h"

namespace egp::convert {
namespace {

bool is_channel_scale(const Shape& small, const Shape& big) {
  return small.size() == 4 && big.size() == 4 && small[0] == big[0] && small[1] == big[1] && small[2] == 1 &&
         small[3] == 1;
}

bool has_constant_input(const Graph& graph, const Node& node) {
  for (ValueId in : node.inputs) {
    if (in != kNoValue && graph.value(in).is_constant()) return true;
  }
  return false;
}

// Fills type and operand order of the egp form; false when there is none.
bool lower(const Graph& graph, const Node& node, Node* lowered) {
  if (node.op_type == "Sigmoid") {
    lowered->op_type = egp_op::kSigmoid;
    return true;
  }
  if (node.inputs.size() != 2) return false;
  const Shape& a = graph.value(node.inputs[0]).shape;
  const Shape& b = graph.value(node.inputs[1]).shape;
  if (node.op_type == "Add") {
    lowered->op_type = egp_op::kAdd;
    lowered->set_activation(Activation::kNone);
    return a == b;
  }
  lowered->op_type = egp_op::kMul;
  if (is_channel_scale(a, b)) std::swap(lowered->inputs[0], lowered->inputs[1]);
  return a == b || is_channel_scale(a, b) || is_channel_scale(b, a);
}

}  // namespace

Status lower_elementwise_ops(Graph& graph) {
  for (int n = 0; n < graph.node_count(); ++n) {
    const Node& node = graph.node(n);
    if (node.dead || !(node.is_onnx("Add") || node.is_onnx("Mul") || node.is_onnx("Sigmoid"))) continue;
    if (has_constant_input(graph, node)) continue;
    Node lowered;
    lowered.name = node.name;
    lowered.domain = Domain::kEgp;
    lowered.inputs = node.inputs;
    lowered.outputs = node.outputs;
    if (lower(graph, node, &lowered)) graph.mutable_node(n) = std::move(lowered);
  }
  return Status::ok_status();
}

}  // namespace egp::convert

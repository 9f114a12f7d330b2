// Layout propagation through elementwise ops: op(M(a), M(b)) == M(op(a, b)) for any data
// movement M that keeps every element (Transpose, Reshape, Flatten, Squeeze, Unsqueeze, Identity)
// applied alike to every operand. Moving Sigmoid / Relu / Add / Mul above such ops lets
// fuse_conv_activation put an activation into the conv that produces its input, and leaves one
// movement where there were several, so an export that applies them after its NHWC permute
// costs no separate pass and no copy per operand (lower_data_movement.cc turns the one permute
// left into a view where it can).
#include "converter/passes/passes.h"
#include "converter/passes/pattern_utils.h"

namespace egp::convert {
namespace {

bool keeps_every_element(const Node& n) {
  return n.is_onnx("Transpose") || n.is_onnx("Reshape") || n.is_onnx("Flatten") || n.is_onnx("Squeeze") ||
         n.is_onnx("Unsqueeze") || n.is_onnx("Identity");
}

bool is_elementwise(const Node& n) {
  return n.is_onnx("Sigmoid") || n.is_onnx("Relu") || n.is_onnx("Add") || n.is_onnx("Mul");
}

// The movement producing every operand of node e, all alike (same op, same input shape, same
// output shape, same perm) and read by e alone; empty when there is none.
std::vector<int> common_movement(const Graph& graph, int e) {
  const Node& node = graph.node(e);
  std::vector<int> movements;
  for (ValueId in : node.inputs) {
    const int m = graph.producer(in);
    if (m < 0 || !keeps_every_element(graph.node(m)) || sole_consumer(graph, in) != e) return {};
    const Node& mv = graph.node(m);
    if (!movements.empty()) {
      const Node& first = graph.node(movements[0]);
      if (mv.op_type != first.op_type || mv.attr_ints("perm") != first.attr_ints("perm") ||
          graph.value(mv.inputs[0]).shape != graph.value(first.inputs[0]).shape ||
          graph.value(in).shape != graph.value(first.outputs[0]).shape) {
        return {};
      }
    }
    if (graph.value(mv.inputs[0]).is_constant()) return {};
    movements.push_back(m);
  }
  return movements;
}

}  // namespace

Status sink_activations(Graph& graph) {
  for (bool changed = true; changed;) {
    changed = false;
    for (int e = 0; e < graph.node_count(); ++e) {
      if (graph.node(e).dead || !is_elementwise(graph.node(e)) || graph.node(e).outputs.size() != 1) continue;
      const std::vector<int> movements = common_movement(graph, e);
      if (movements.empty()) continue;
      // e reads the movements' inputs and writes a new value t; the first movement then reads t
      // and writes e's output; the other movements go.
      const ValueId x0 = graph.node(movements[0]).inputs[0];
      Value t;
      t.name = graph.unique_value_name(graph.value(x0).name + "_" + graph.node(e).op_type);
      t.shape = graph.value(x0).shape;
      t.has_shape = true;
      const ValueId t_id = graph.add_value(std::move(t));
      const ValueId out = graph.node(e).outputs[0];
      std::vector<ValueId> operands;
      for (int m : movements) operands.push_back(graph.node(m).inputs[0]);
      Node& op = graph.mutable_node(e);
      op.inputs = operands;
      op.outputs = {t_id};
      Node& mv = graph.mutable_node(movements[0]);
      mv.inputs[0] = t_id;
      mv.outputs = {out};
      for (size_t i = 1; i < movements.size(); ++i) {
        if (movements[i] != movements[0]) graph.kill_node(movements[i]);
      }
      changed = true;
    }
    if (changed) EGP_RETURN_IF_ERROR(graph.sort_topologically());
  }
  return Status::ok_status();
}

}  // namespace egp::convert

// Layout propagation for elementwise activations: act(M(x)) == M(act(x)) for any data movement
// M that keeps every element (Transpose, Reshape, Flatten, Squeeze, Unsqueeze, Identity). Moving
// Sigmoid / Relu above such ops lets fuse_conv_activation put it into the conv that produces x,
// so an export that applies the sigmoid after its NHWC permute costs no separate pass (and the
// permute itself usually becomes a view, lower_data_movement.cc).
#include "converter/passes/passes.h"
#include "converter/passes/pattern_utils.h"

namespace egp::convert {
namespace {

bool keeps_every_element(const Node& n) {
  return n.is_onnx("Transpose") || n.is_onnx("Reshape") || n.is_onnx("Flatten") || n.is_onnx("Squeeze") ||
         n.is_onnx("Unsqueeze") || n.is_onnx("Identity");
}

}  // namespace

Status sink_activations(Graph& graph) {
  for (bool changed = true; changed;) {
    changed = false;
    for (int s = 0; s < graph.node_count(); ++s) {
      const Node& act = graph.node(s);
      if (act.dead || !(act.is_onnx("Sigmoid") || act.is_onnx("Relu")) || act.inputs.size() != 1) continue;
      const ValueId moved = act.inputs[0];
      const int m = graph.producer(moved);
      if (m < 0 || !keeps_every_element(graph.node(m)) || sole_consumer(graph, moved) != s) continue;
      const ValueId x = graph.node(m).inputs[0];
      if (graph.value(x).is_constant()) continue;
      // act reads x and writes a new value t; the movement then reads t and writes act's output.
      Value t;
      t.name = graph.unique_value_name(graph.value(x).name + "_" + act.op_type);
      t.shape = graph.value(x).shape;
      t.has_shape = true;
      const ValueId t_id = graph.add_value(std::move(t));
      const ValueId out = graph.node(s).outputs[0];
      Node& a = graph.mutable_node(s);
      a.inputs = {x};
      a.outputs = {t_id};
      Node& mv = graph.mutable_node(m);
      mv.inputs[0] = t_id;
      mv.outputs = {out};
      changed = true;
    }
    if (changed) EGP_RETURN_IF_ERROR(graph.sort_topologically());
  }
  return Status::ok_status();
}

}  // namespace egp::convert

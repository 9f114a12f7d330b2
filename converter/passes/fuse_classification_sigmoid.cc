// Classification sigmoid: the classifier applies Sigmoid after concatenating its levels. A
// sigmoid is elementwise, so it commutes with the Transpose/Reshape/Concat data movement and can
// run as each level conv's fused activation instead; the head views then make the data movement
// disappear too.
#include <vector>

#include "converter/passes/passes.h"
#include "converter/passes/pattern_utils.h"

namespace egp::convert {
namespace {

bool is_data_movement(const Node& node) {
  // Single-output ops only: a sigmoid moved above a Split would reach its other outputs too.
  return node.is_onnx("Reshape") || node.is_onnx("Transpose") || node.is_onnx("Concat") || node.is_onnx("Flatten") ||
         node.is_onnx("Squeeze") || node.is_onnx("Unsqueeze") || node.is_onnx("Slice") || node.is_onnx("Gather") ||
         node.is_onnx("Identity");
}

// Finds the convs feeding `value` through data movement only, each read by nothing else.
bool find_level_convs(const Graph& graph, ValueId value, int consumer, std::vector<int>* convs) {
  const int p = graph.producer(value);
  if (p < 0 || sole_consumer(graph, value) != consumer) return false;
  const Node& node = graph.node(p);
  if (node.is_egp_conv()) {
    if (node.activation() != Activation::kNone) return false;
    convs->push_back(p);
    return true;
  }
  if (!is_data_movement(node)) return false;
  const size_t data_inputs = node.is_onnx("Concat") ? node.inputs.size() : 1;
  for (size_t i = 0; i < data_inputs; ++i) {
    if (!find_level_convs(graph, node.inputs[i], p, convs)) return false;
  }
  return true;
}

}  // namespace

Status fuse_classification_sigmoid(Graph& graph) {
  for (int s = 0; s < graph.node_count(); ++s) {
    const Node& sig = graph.node(s);
    if (sig.dead || !sig.is_onnx("Sigmoid")) continue;
    const int concat = graph.producer(sig.inputs[0]);
    if (concat < 0 || !graph.node(concat).is_onnx("Concat")) continue;
    std::vector<int> convs;
    if (!find_level_convs(graph, sig.inputs[0], s, &convs)) continue;
    const ValueId out = sig.outputs[0];
    for (int c : convs) graph.mutable_node(c).set_activation(Activation::kSigmoid);
    graph.mutable_node(concat).outputs[0] = out;
    graph.kill_node(s);
  }
  return Status::ok_status();
}

}  // namespace egp::convert

// Head output views. Each head output is Concat(axis=1) over levels of
//   Reshape[1, H*W*A, K](Transpose[0,2,3,1](conv_L))
// Once activations are NHWC, a level conv's [1,H,W,A*K] output already has exactly the bytes of
// its [1, H*W*A, K] slice, and the levels are consecutive in the concatenated output. So each
// level conv writes straight into the output: its output tensor becomes a view of the flat graph
// output at element offset sum_{l<L} H_l*W_l*A*K, and the Transpose/Reshape/Concat go away.
#include <vector>

#include "converter/passes/passes.h"
#include "converter/passes/pattern_utils.h"

namespace egp::convert {
namespace {

bool is_reshape_like(const Node& n) {
  return n.is_onnx("Reshape") || n.is_onnx("Flatten") || n.is_onnx("Squeeze") || n.is_onnx("Unsqueeze");
}

struct Level {
  int conv = -1;
  std::vector<int> movement;  // the Transpose and Reshape nodes to remove
};

// value <- Reshape* <- Transpose[0,2,3,1] <- conv, every link read only by the next one.
bool match_level(const Graph& graph, ValueId value, int consumer, Level* level) {
  int p = graph.producer(value);
  while (p >= 0 && is_reshape_like(graph.node(p)) && sole_consumer(graph, value) == consumer) {
    level->movement.push_back(p);
    consumer = p;
    value = graph.node(p).inputs[0];
    p = graph.producer(value);
  }
  if (level->movement.empty() || p < 0 || sole_consumer(graph, value) != consumer) return false;
  const Node& tr = graph.node(p);
  if (!tr.is_onnx("Transpose") || tr.attr_ints("perm") != std::vector<int64_t>{0, 2, 3, 1}) return false;
  level->movement.push_back(p);
  const ValueId conv_out = tr.inputs[0];
  level->conv = graph.producer(conv_out);
  return level->conv >= 0 && graph.node(level->conv).is_egp_conv() && sole_consumer(graph, conv_out) == p;
}

}  // namespace

Status head_output_views(Graph& graph) {
  for (ValueId out : std::vector<ValueId>(graph.outputs)) {
    const Shape& shape = graph.value(out).shape;
    // Level slices are consecutive only when nothing precedes the concat axis.
    if (shape.size() != 3 || shape[0] != 1) continue;
    const int producer = graph.producer(out);
    if (producer < 0) continue;
    std::vector<ValueId> parts;
    int concat = -1;
    if (graph.node(producer).is_onnx("Concat")) {
      const int64_t axis = graph.node(producer).attr_int("axis", 0);
      if (axis != 1 && axis != -2) continue;
      concat = producer;
      parts = graph.node(producer).inputs;
    } else {
      parts = {out};  // a single level
    }
    std::vector<Level> levels(parts.size());
    bool ok = true;
    for (size_t i = 0; i < parts.size() && ok; ++i) {
      ok = match_level(graph, parts[i], concat >= 0 ? concat : -1, &levels[i]);
      if (concat < 0 && ok) {
        // Without a Concat the chain ends at the graph output itself.
        ok = levels[i].movement.size() >= 2;
      }
    }
    if (!ok) continue;
    int64_t offset = 0;
    for (const Level& level : levels) {
      const ValueId conv_out = graph.node(level.conv).outputs[0];
      Value& v = graph.mutable_value(conv_out);
      v.view_of = out;
      v.view_offset = offset;
      offset += shape_numel(v.shape);
      for (int m : level.movement) graph.kill_node(m);
    }
    if (concat >= 0) graph.kill_node(concat);
    graph.mutable_value(out).flat = true;
    graph.output_paths[out] = "fast path: " + std::to_string(levels.size()) + " level convs write their slices (views)";
  }
  return Status::ok_status();
}

}  // namespace egp::convert

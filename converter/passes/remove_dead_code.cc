// Dead code removal: keeps the nodes that reach a graph output, directly or through a value that
// is a view of one (the head level convs write into their output slices).
#include <vector>

#include "converter/passes/passes.h"

namespace egp::convert {

Status remove_dead_code(Graph& graph) {
  std::vector<bool> needed(graph.value_count(), false);
  for (ValueId out : graph.outputs) needed[out] = true;
  for (int n = graph.node_count(); n-- > 0;) {
    const Node& node = graph.node(n);
    if (node.dead) continue;
    bool live = false;
    for (ValueId out : node.outputs) {
      if (out == kNoValue) continue;
      const Value& v = graph.value(out);
      live |= needed[out] || (v.view_of != kNoValue && needed[v.view_of]);
    }
    if (!live) {
      graph.kill_node(n);
      continue;
    }
    for (ValueId in : node.inputs) {
      if (in != kNoValue) needed[in] = true;
    }
  }
  return Status::ok_status();
}

}  // namespace egp::convert

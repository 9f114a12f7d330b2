// Static shape inference over the imported ONNX ops. It also rejects, with the node's name, op
// type and input shapes, every op and attribute the converter cannot handle, so a bad model fails
// at import instead of deep inside a pass.
#pragma once

#include "base/status.h"
#include "converter/ir/graph.h"

namespace egp::convert {

// Checks node `index` and sets the shape and element type of its outputs. When all inputs are
// constant and the op can be evaluated (constant_eval.h), the outputs also get their data, so
// shape arithmetic downstream (Reshape targets, Pad amounts) sees real numbers.
Status infer_node(Graph& graph, int index);

// infer_node over every live node in order (the graph must be topologically sorted).
Status infer_graph(Graph& graph);

}  // namespace egp::convert

// Evaluates ONNX nodes whose inputs are all constant: the shape arithmetic torch emits for F.pad at
// opset >= 11 (Constant/ConstantOfShape/Concat/Reshape/Slice/Transpose/Cast), the BiFPN fusion
// weights (Relu/ReduceSum/Add/Div/Gather) and the usual Shape/Unsqueeze/Squeeze helpers.
#pragma once

#include <vector>

#include "base/status.h"
#include "converter/ir/graph.h"

namespace egp::convert {

// True for the op types evaluate_node() implements.
bool is_evaluable(const Node& node);

// Computes the outputs of node `index`. Every input must be constant, except for Shape, which
// only needs the input's static shape. Output shapes must already be inferred (infer_node).
Status evaluate_node(const Graph& graph, int index, std::vector<TensorData>* outputs);

}  // namespace egp::convert

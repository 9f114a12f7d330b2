// Human-readable views of the IR: op counts and the `--dump` listing.
#pragma once

#include <map>
#include <string>

#include "converter/ir/graph.h"

namespace egp::convert {

// Live nodes per op type; egp ops are counted as "Conv2D", ONNX ops still left as "onnx.Pad".
std::map<std::string, int> count_ops(const Graph& graph);

// "Add 9, Conv2D 81, ..." in name order.
std::string format_op_counts(const std::map<std::string, int>& counts);

// Op counts, then one line per op: index, type, name, inputs and outputs with shapes, params.
std::string dump_graph(const Graph& graph);

}  // namespace egp::convert

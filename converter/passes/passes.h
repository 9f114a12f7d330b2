// The rewrite passes, one per file. Each takes the graph in topological order, rewrites it in
// place (marking nodes dead, appending new ones) and returns an error only for a model it cannot
// represent; the pipeline drops dead nodes and re-sorts between passes.
#pragma once

#include <string>
#include <vector>

#include "base/status.h"
#include "converter/ir/graph.h"

namespace egp::convert {

// Removes every node whose outputs the front end already evaluated, and evaluates any node whose
// inputs have all become constant since.
Status fold_constants(Graph& graph);
// Drops Identity nodes and zero-amount Pads, keeping graph output names.
Status remove_identity(Graph& graph);
// Conv -> BatchNormalization becomes one Conv with scaled weights and bias.
Status fold_batch_norm(Graph& graph);
// Conv, MaxPool, GlobalAveragePool, Upsample/Resize -> egp Conv2D/DepthwiseConv2D, MaxPool2D
// (NEG_INF padding), GlobalAveragePool, Upsample.
Status lower_layer_ops(Graph& graph);
// A zero spatial Pad before a conv becomes the conv's explicit padding.
Status fold_pad_into_conv(Graph& graph);
// A zero spatial Pad before a MaxPool becomes a ZERO-padded MaxPool2D.
Status fold_pad_into_max_pool(Graph& graph);
// x * sigmoid(x) -> SWISH on the producing conv, or a standalone Swish.
Status fuse_swish(Graph& graph);
// conv -> Sigmoid / Relu (single consumer) -> activation SIGMOID / RELU on the conv.
Status fuse_conv_activation(Graph& graph);
// swish(sum_i c_i * t_i) with scalar constants c_i -> WeightedSum, absorbing single-use
// Upsample(2x) and zero-padded 3x3/2 MaxPool producers of the t_i.
Status fuse_weighted_sum(Graph& graph);
// Sigmoid(Concat(levels)) -> activation SIGMOID on each level's final conv.
Status fuse_classification_sigmoid(Graph& graph);
// Concat(last axis) of per-level head convs (translation xy + z) -> one conv with the output
// channels interleaved per anchor.
Status merge_translation_head(Graph& graph);
// Transpose/Reshape/Concat after the head convs -> conv outputs as views of the flat output.
Status head_output_views(Graph& graph);
// Sigmoid / Relu after a Transpose or reshape-like op moves before it (an elementwise op commutes
// with data movement), so it can fuse into the producing conv.
Status sink_activations(Graph& graph);
// Every remaining layout op -> strided windows, stored as views where the bytes already line up,
// else egp Copy (lower_data_movement.cc).
Status lower_data_movement(Graph& graph);
// Remaining Add / Mul / Sigmoid -> egp Add / Mul / Sigmoid.
Status lower_elementwise_ops(Graph& graph);
// Removes nodes that contribute to no graph output.
Status remove_dead_code(Graph& graph);
// Fails, naming the node, if any ONNX op is left (nothing in egp can run it).
Status check_lowered(Graph& graph);
// NCHW -> NHWC activation shapes, OIHW -> OHWI conv weights, [C,1,kh,kw] -> [kh,kw,C] depthwise.
Status convert_to_nhwc(Graph& graph);

struct Pass {
  const char* name;
  Status (*run)(Graph&);
};

// The passes `egopose convert` runs, in order.
const std::vector<Pass>& default_pipeline();

// Runs `passes` in order, re-sorting the graph after each one. Stops at `stop_after` (a pass
// name) when non-empty, which the pass tests use to look at intermediate graphs.
Status run_pipeline(Graph& graph, const std::vector<Pass>& passes, const std::string& stop_after = "");

}  // namespace egp::convert

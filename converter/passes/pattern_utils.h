// Matching and rewriting helpers shared by the passes.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <string>

#include "converter/ir/graph.h"

namespace egp::convert {

// The only consumer of `id` (a node index), or -1 when it has none, several, or is a graph output.
int sole_consumer(const Graph& graph, ValueId id);

// The producer of `id` if it is a live node of the given egp/ONNX type, else -1.
int producer_if_egp(const Graph& graph, ValueId id, const char* egp_type);
int producer_if_onnx(const Graph& graph, ValueId id, const char* onnx_type);

// For an ONNX Pad on a 4-D tensor that pads only H and W, with non-negative amounts (the front end
// already rejected non-zero values and non-constant modes): the amounts as (top, left, bottom, right).
bool spatial_zero_pad(const Graph& graph, const Node& pad, std::array<int64_t, 4>* tlbr);

// Folds every spatial zero Pad into each consumer that reads it as its first input and that
// `takes` accepts: the consumer's "pads" grow by the Pad's amounts, `finish` (when given) completes
// it, and it reads the Pad's source instead. A Pad nothing reads any more dies.
void fold_zero_pad_into(Graph& graph, bool (*takes)(const Node& consumer), void (*finish)(Node& consumer));

// The single float of a one-element float constant.
bool scalar_constant(const Graph& graph, ValueId id, float* value);

// TF-style SAME padding (begin, end) of one axis, as the network's F.pad computes it.
std::array<int64_t, 2> same_padding(int64_t size, int64_t kernel, int64_t stride);

// Name of the earliest node of a fused group: the schema stores the first ONNX node's name.
// Nodes are topologically ordered, so that is the one with the lowest index.
const std::string& first_name(const Graph& graph, std::initializer_list<int> nodes);

}  // namespace egp::convert

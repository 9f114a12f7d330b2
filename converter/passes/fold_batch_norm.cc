// BatchNormalization folding (models exported with TrainingMode.PRESERVE keep their BNs):
// y = gamma * (conv(x) - mean) / sqrt(var + eps) + beta  ==  conv'(x) with
// W'[o] = W[o] * s[o], b'[o] = (b[o] - mean[o]) * s[o] + beta[o], s = gamma / sqrt(var + eps).
// New weight constants are created, so a conv whose weights are shared (the heads' per-level BNs
// after shared convs) gets its own folded copy.
#include <cmath>

#include "converter/passes/passes.h"
#include "converter/passes/pattern_utils.h"

namespace egp::convert {

Status fold_batch_norm(Graph& graph) {
  for (int n = 0; n < graph.node_count(); ++n) {
    const Node& bn = graph.node(n);
    if (bn.dead || !bn.is_onnx("BatchNormalization")) continue;
    for (size_t i = 1; i < bn.outputs.size(); ++i) {
      if (bn.outputs[i] != kNoValue && (!graph.consumers(bn.outputs[i]).empty() || graph.is_graph_output(bn.outputs[i]))) {
        return unsupported("BatchNormalization statistics outputs are used: " + graph.describe_node(n));
      }
    }
    const int conv_index = producer_if_onnx(graph, bn.inputs[0], "Conv");
    if (conv_index < 0 || sole_consumer(graph, bn.inputs[0]) != n) continue;  // left for emission to report
    bool constant_params = true;
    for (size_t i = 1; i < 5; ++i) constant_params &= graph.value(bn.inputs[i]).is_constant();
    if (!constant_params) continue;

    const Node& conv = graph.node(conv_index);
    const TensorData& w = *graph.value(conv.inputs[1]).data;
    const bool has_bias = conv.inputs.size() > 2 && conv.inputs[2] != kNoValue;
    const TensorData* b = has_bias ? graph.value(conv.inputs[2]).data.get() : nullptr;
    const TensorData& gamma = *graph.value(bn.inputs[1]).data;
    const TensorData& beta = *graph.value(bn.inputs[2]).data;
    const TensorData& mean = *graph.value(bn.inputs[3]).data;
    const TensorData& var = *graph.value(bn.inputs[4]).data;
    const double eps = bn.attr_float("epsilon", 1e-5f);
    const int64_t out_channels = w.dims[0];
    const int64_t per_channel = w.numel() / out_channels;

    std::vector<float> folded_w(w.floats.size());
    std::vector<float> folded_b(out_channels);
    for (int64_t o = 0; o < out_channels; ++o) {
      const double s = gamma.floats[o] / std::sqrt(static_cast<double>(var.floats[o]) + eps);
      for (int64_t k = 0; k < per_channel; ++k) {
        folded_w[o * per_channel + k] = static_cast<float>(w.floats[o * per_channel + k] * s);
      }
      const double bias = b ? b->floats[o] : 0.0;
      folded_b[o] = static_cast<float>((bias - mean.floats[o]) * s + beta.floats[o]);
    }
    const std::string base = graph.value(conv.inputs[1]).name;
    const ValueId new_w = graph.add_constant(base + "_bn", TensorData::from_floats(w.dims, std::move(folded_w)));
    const ValueId new_b = graph.add_constant(base + "_bn_bias", TensorData::from_floats({out_channels}, std::move(folded_b)));
    const ValueId bn_out = bn.outputs[0];
    Node& c = graph.mutable_node(conv_index);
    c.inputs.resize(3);
    c.inputs[1] = new_w;
    c.inputs[2] = new_b;
    c.outputs[0] = bn_out;
    graph.kill_node(n);
  }
  return Status::ok_status();
}

}  // namespace egp::convert

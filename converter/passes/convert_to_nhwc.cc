// NCHW -> NHWC relayout, the last pass before emission. Activations become [N,H,W,C]; graph
// inputs and outputs remember the ONNX shape in onnx_shape. Conv weights OIHW become OHWI
// ([out, kh, kw, in/groups]); depthwise [C*m,1,kh,kw] becomes [kh,kw,C*m]. Shared weights are
// transposed once.
#include <map>

#include "converter/passes/passes.h"

namespace egp::convert {
namespace {

Shape nhwc(const Shape& s) { return {s[0], s[2], s[3], s[1]}; }

ValueId transposed_weights(Graph& graph, ValueId w, bool depthwise, std::map<ValueId, ValueId>* cache) {
  auto it = cache->find(w);
  if (it != cache->end()) return it->second;
  const TensorData& src = *graph.value(w).data;
  const int64_t o = src.dims[0], i = src.dims[1], kh = src.dims[2], kw = src.dims[3];
  std::vector<float> dst(src.floats.size());
  for (int64_t a = 0; a < o; ++a) {
    for (int64_t b = 0; b < i; ++b) {
      for (int64_t y = 0; y < kh; ++y) {
        for (int64_t x = 0; x < kw; ++x) {
          const float v = src.floats[((a * i + b) * kh + y) * kw + x];
          if (depthwise) {
            dst[(y * kw + x) * o + a] = v;  // [kh, kw, C*m]
          } else {
            dst[((a * kh + y) * kw + x) * i + b] = v;  // [O, kh, kw, I]
          }
        }
      }
    }
  }
  Shape dims = depthwise ? Shape{kh, kw, o} : Shape{o, kh, kw, i};
  const ValueId id = graph.add_constant(graph.value(w).name + (depthwise ? "_hwc" : "_ohwi"),
                                        TensorData::from_floats(dims, std::move(dst)));
  (*cache)[w] = id;
  return id;
}

}  // namespace

Status convert_to_nhwc(Graph& graph) {
  if (graph.nhwc) return Status::ok_status();
  std::vector<bool> activation(graph.value_count(), false);
  for (int n = 0; n < graph.node_count(); ++n) {
    const Node& node = graph.node(n);
    if (node.dead) continue;
    for (ValueId v : node.outputs) {
      if (v != kNoValue) activation[v] = true;
    }
    for (ValueId v : node.inputs) {
      if (v != kNoValue && !graph.value(v).is_constant()) activation[v] = true;
    }
  }
  for (ValueId v : graph.inputs) activation[v] = true;
  for (ValueId v : graph.outputs) activation[v] = true;

  for (ValueId v : graph.inputs) graph.mutable_value(v).onnx_shape = graph.value(v).shape;
  for (ValueId v : graph.outputs) graph.mutable_value(v).onnx_shape = graph.value(v).shape;
  for (ValueId v = 0; v < static_cast<ValueId>(activation.size()); ++v) {
    Value& value = graph.mutable_value(v);
    if (activation[v] && !value.is_constant() && !value.flat && value.shape.size() == 4) value.shape = nhwc(value.shape);
  }

  std::map<ValueId, ValueId> dense_cache, depthwise_cache;
  for (int n = 0; n < graph.node_count(); ++n) {
    if (graph.node(n).dead || !graph.node(n).is_egp_conv()) continue;
    const bool depthwise = graph.node(n).is_egp(egp_op::kDepthwiseConv2D);
    const ValueId w = graph.node(n).inputs[1];
    const ValueId t = transposed_weights(graph, w, depthwise, depthwise ? &depthwise_cache : &dense_cache);
    graph.mutable_node(n).inputs[1] = t;
  }
  graph.nhwc = true;
  return Status::ok_status();
}

}  // namespace egp::convert

// Lowers the ONNX layer ops to their egp counterparts, checking what the runtime can do:
//   Conv              -> Conv2D (any group count) or DepthwiseConv2D (group == C, multiplier 1)
//   MaxPool           -> MaxPool2D with NEG_INF padding (ONNX semantics)
//   GlobalAveragePool -> GlobalAveragePool
//   Upsample/Resize   -> Upsample, only for an integer nearest-neighbour scale equal on H and W
// Weights stay OIHW until convert_to_nhwc.
#include <cmath>
#include <string>

#include "converter/passes/passes.h"

namespace egp::convert {
namespace {

Node make_egp(const Node& from, const char* type) {
  Node n;
  n.name = from.name;
  n.op_type = type;
  n.domain = Domain::kEgp;
  n.outputs = {from.outputs[0]};
  return n;
}

void lower_conv(Graph& graph, int index) {
  const Node& conv = graph.node(index);
  const Shape& x = graph.value(conv.inputs[0]).shape;
  const Shape& w = graph.value(conv.inputs[1]).shape;
  const int64_t group = conv.attr_int("group", 1);
  const bool depthwise = group == x[1] && group > 1 && w[0] == group && w[1] == 1;
  Node n = make_egp(conv, depthwise ? egp_op::kDepthwiseConv2D : egp_op::kConv2D);
  n.inputs = {conv.inputs[0], conv.inputs[1]};
  if (conv.inputs.size() > 2 && conv.inputs[2] != kNoValue) n.inputs.push_back(conv.inputs[2]);
  n.set_ints("kernel", {w[2], w[3]});
  n.set_ints("strides", conv.attr_ints("strides", {1, 1}));
  n.set_ints("pads", conv.attr_ints("pads", {0, 0, 0, 0}));  // ONNX order = top, left, bottom, right
  if (!depthwise) n.set_int("groups", group);
  n.set_activation(Activation::kNone);
  graph.mutable_node(index) = std::move(n);
}

void lower_max_pool(Graph& graph, int index) {
  const Node& pool = graph.node(index);
  Node n = make_egp(pool, egp_op::kMaxPool2D);
  n.inputs = {pool.inputs[0]};
  n.set_ints("kernel", pool.attr_ints("kernel_shape"));
  n.set_ints("strides", pool.attr_ints("strides", {1, 1}));
  n.set_ints("pads", pool.attr_ints("pads", {0, 0, 0, 0}));
  n.set_int("pad_value", static_cast<int64_t>(PadValue::kNegInf));
  graph.mutable_node(index) = std::move(n);
}

// ONNX Resize-11 nearest: the source index of output index x along one axis.
int64_t nearest_source(const std::string& coord_mode, const std::string& nearest_mode, int64_t x, int64_t in,
                       int64_t out, double scale) {
  double src;
  if (coord_mode == "half_pixel") {
    src = (x + 0.5) / scale - 0.5;
  } else if (coord_mode == "pytorch_half_pixel") {
    src = out > 1 ? (x + 0.5) / scale - 0.5 : 0.0;
  } else if (coord_mode == "align_corners") {
    src = out == 1 ? 0.0 : x * static_cast<double>(in - 1) / static_cast<double>(out - 1);
  } else if (coord_mode == "tf_half_pixel_for_nn") {
    src = (x + 0.5) / scale;
  } else {  // asymmetric
    src = x / scale;
  }
  int64_t i;
  if (nearest_mode == "floor") {
    i = static_cast<int64_t>(std::floor(src));
  } else if (nearest_mode == "ceil") {
    i = static_cast<int64_t>(std::ceil(src));
  } else if (nearest_mode == "round_prefer_ceil") {
    i = static_cast<int64_t>(std::floor(src + 0.5));
  } else {  // round_prefer_floor
    i = static_cast<int64_t>(std::ceil(src - 0.5));
  }
  return std::min(std::max<int64_t>(i, 0), in - 1);
}

Status lower_upsample(Graph& graph, int index) {
  const Node& up = graph.node(index);
  const Shape& x = graph.value(up.inputs[0]).shape;
  const Shape& y = graph.value(up.outputs[0]).shape;
  auto reject = [&](const std::string& why) {
    return unsupported(why + " (only integer nearest upsampling, equal on H and W): " + graph.describe_node(index));
  };
  if (x.size() != 4 || y[0] != x[0] || y[1] != x[1]) return reject("resizes N or C");
  if (y[2] % x[2] != 0 || y[3] % x[3] != 0 || y[2] / x[2] != y[3] / x[3]) return reject("non-integer scale");
  const int64_t scale = y[2] / x[2];
  // Upsample-9 and Resize-10 replicate (asymmetric + floor). From opset 11 the attributes pick
  // the coordinate mapping, so check that it really is out[i] = in[i / scale] on both axes.
  if (up.op_type == "Resize" && graph.opset >= 11) {
    const std::string coord = up.attr_string("coordinate_transformation_mode", "half_pixel");
    const std::string nearest = up.attr_string("nearest_mode", "round_prefer_floor");
    for (int axis = 2; axis < 4; ++axis) {
      for (int64_t i = 0; i < y[axis]; ++i) {
        if (nearest_source(coord, nearest, i, x[axis], y[axis], static_cast<double>(scale)) != i / scale) {
          return reject("coordinate_transformation_mode=" + coord + " nearest_mode=" + nearest + " does not replicate");
        }
      }
    }
  }
  if (scale == 1) {
    graph.replace_uses(up.outputs[0], up.inputs[0]);
    graph.kill_node(index);
    return Status::ok_status();
  }
  Node n = make_egp(up, egp_op::kUpsample);
  n.inputs = {up.inputs[0]};
  n.set_int("scale", scale);
  graph.mutable_node(index) = std::move(n);
  return Status::ok_status();
}

}  // namespace

Status lower_layer_ops(Graph& graph) {
  for (int n = 0; n < graph.node_count(); ++n) {
    const Node& node = graph.node(n);
    if (node.dead || node.domain != Domain::kOnnx) continue;
    if (node.op_type == "Conv") {
      lower_conv(graph, n);
    } else if (node.op_type == "MaxPool") {
      lower_max_pool(graph, n);
    } else if (node.op_type == "GlobalAveragePool") {
      Node g = make_egp(node, egp_op::kGlobalAveragePool);
      g.inputs = {node.inputs[0]};
      graph.mutable_node(n) = std::move(g);
    } else if (node.op_type == "Upsample" || node.op_type == "Resize") {
      EGP_RETURN_IF_ERROR(lower_upsample(graph, n));
    }
  }
  return Status::ok_status();
}

}  // namespace egp::convert

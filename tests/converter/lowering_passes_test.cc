// Lowering and layout passes on hand-built graphs: ONNX layer ops to egp ops (with the Resize
// coordinate-mapping check), elementwise lowering, dead code removal and the NHWC relayout.
#include <doctest/doctest.h>

#include "converter/onnx/shape_inference.h"
#include "converter/passes/passes.h"
#include "tests/converter/converter_test_util.h"
#include "tests/converter/graph_builder.h"

namespace egp::test {
namespace {

using convert::Node;
using convert::Shape;
using convert::TensorData;
using convert::ValueId;

std::vector<float> iota_floats(size_t n) {
  std::vector<float> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = static_cast<float>(i);
  return v;
}

GraphBuilder resize_graph(const char* coordinate_mode, const char* nearest_mode) {
  GraphBuilder b(13);
  const ValueId x = b.input("input", {1, 2, 4, 4});
  Node& r = b.node("Resize", {x, convert::kNoValue, b.floats("scales", {4}, {1, 1, 2, 2})}, "up");
  r.attrs["coordinate_transformation_mode"].kind = convert::Attribute::Kind::kString;
  r.attrs["coordinate_transformation_mode"].s = coordinate_mode;
  r.attrs["nearest_mode"].kind = convert::Attribute::Kind::kString;
  r.attrs["nearest_mode"].s = nearest_mode;
  b.g.outputs = {b.out(r)};
  return b;
}

TEST_CASE("lower_layer_ops: Resize becomes Upsample only when its nearest mapping replicates") {
  for (auto [coord, nearest] : std::vector<std::pair<const char*, const char*>>{
           {"asymmetric", "floor"},
           {"half_pixel", "round_prefer_floor"},
           {"pytorch_half_pixel", "round_prefer_ceil"},
           {"align_corners", "round_prefer_floor"}}) {  // x*(n-1)/(2n-1) rounds to x/2 at 2x
    const std::string mapping = std::string(coord) + " + " + nearest;
    CAPTURE(mapping);
    GraphBuilder b = resize_graph(coord, nearest);
    REQUIRE(convert::infer_graph(b.g).ok());
    REQUIRE(convert::lower_layer_ops(b.g).ok());
    CHECK(count_ops(b.g, "egp.Upsample") == 1);
  }
  for (auto [coord, nearest] : std::vector<std::pair<const char*, const char*>>{{"align_corners", "floor"},
                                                                                 {"asymmetric", "ceil"}}) {
    const std::string mapping = std::string(coord) + " + " + nearest;
    CAPTURE(mapping);
    GraphBuilder b = resize_graph(coord, nearest);
    REQUIRE(convert::infer_graph(b.g).ok());
    const Status s = convert::lower_layer_ops(b.g);
    CHECK(s.code() == StatusCode::kUnsupported);
    CHECK(s.message().find("'/up'") != std::string::npos);
    CHECK(s.message().find("[1,2,4,4]") != std::string::npos);
  }
}

TEST_CASE("lower_layer_ops: group == channels is depthwise, other groups stay a grouped Conv2D") {
  GraphBuilder b(9);
  const ValueId x = b.input("input", {1, 4, 8, 8});
  Node& dw = b.node("Conv", {x, b.floats("wd", {4, 1, 3, 3}, iota_floats(36))}, "dw");
  dw.set_int("group", 4);
  Node& grouped = b.node("Conv", {b.out(dw), b.floats("wg", {8, 2, 1, 1}, iota_floats(16))}, "grouped");
  grouped.set_int("group", 2);
  b.g.outputs = {b.out(b.g.node(1))};
  REQUIRE(convert::infer_graph(b.g).ok());
  REQUIRE(convert::lower_layer_ops(b.g).ok());
  CHECK(b.g.node(0).is_egp(convert::egp_op::kDepthwiseConv2D));
  CHECK(b.g.node(1).is_egp(convert::egp_op::kConv2D));
  CHECK(b.g.node(1).attr_int("groups", 1) == 2);
}

TEST_CASE("lower_elementwise_ops: the SE gate Mul puts the full tensor first, constant operands stay ONNX") {
  GraphBuilder b(13);
  const ValueId x = b.input("input", {1, 4, 8, 8});
  Node& gap = b.node("GlobalAveragePool", {x}, "gap");
  Node& mul = b.node("Mul", {b.out(gap), x}, "gated");
  Node& scaled = b.node("Mul", {b.out(mul), b.floats("two", {}, {2.0f})}, "scaled");
  b.g.outputs = {b.out(scaled)};
  REQUIRE(convert::infer_graph(b.g).ok());
  REQUIRE(convert::lower_layer_ops(b.g).ok());
  REQUIRE(convert::lower_elementwise_ops(b.g).ok());
  const Node& lowered = b.g.node(1);
  REQUIRE(lowered.is_egp(convert::egp_op::kMul));
  CHECK(lowered.inputs[0] == x);
  CHECK(b.g.node(2).is_onnx("Mul"));  // x * 2 has no egp form: reported at emission
}

TEST_CASE("check_lowered: an op left without an egp form is named with its ONNX shapes") {
  GraphBuilder b(13);
  const ValueId x = b.input("input", {1, 4, 8, 8});
  const ValueId y = b.out(b.node("Mul", {x, b.floats("two", {}, {2.0f})}, "scaled"));
  b.g.outputs = {y};
  REQUIRE(convert::infer_graph(b.g).ok());
  const Status s = convert::run_pipeline(b.g, convert::default_pipeline());
  CHECK(s.code() == StatusCode::kUnsupported);
  const std::string m = s.message();
  CAPTURE(m);
  CHECK(m.find("check_lowered") == 0);
  CHECK(m.find("node '/scaled' (Mul, inputs: 'input' [1,4,8,8], 'two' [] const)") != std::string::npos);
}

TEST_CASE("remove_dead_code: keeps what reaches an output, including through views") {
  GraphBuilder b(9);
  const ValueId x = b.input("input", {1, 4, 8, 8});
  const ValueId used = b.out(b.node("Sigmoid", {x}, "used"));
  b.node("Relu", {x}, "dangling");
  const ValueId viewed = b.out(b.node("Sigmoid", {x}, "viewed"));
  convert::Value flat;
  flat.name = "flat";
  flat.shape = {1, 2 * 256, 1};
  flat.has_shape = true;
  flat.flat = true;
  const ValueId flat_id = b.g.add_value(flat);
  b.g.mutable_value(viewed).view_of = flat_id;
  b.g.outputs = {used, flat_id};
  REQUIRE(convert::infer_graph(b.g).ok());
  REQUIRE(convert::remove_dead_code(b.g).ok());
  REQUIRE(b.g.sort_topologically().ok());
  CHECK(b.g.node_count() == 2);
  CHECK(count_ops(b.g, "Relu") == 0);
}

TEST_CASE("convert_to_nhwc: activations NHWC, OIHW weights to OHWI, depthwise to [kh,kw,C]") {
  GraphBuilder b(9);
  const ValueId x = b.input("input", {1, 2, 4, 4});
  b.node("Conv", {x, b.floats("w", {3, 2, 1, 2}, iota_floats(12))}, "conv");
  b.node("Conv", {b.out(b.g.node(0)), b.floats("wd", {3, 1, 2, 1}, iota_floats(6))}, "dw").set_int("group", 3);
  b.g.outputs = {b.out(b.g.node(1))};
  REQUIRE(convert::infer_graph(b.g).ok());
  REQUIRE(convert::lower_layer_ops(b.g).ok());
  REQUIRE(convert::convert_to_nhwc(b.g).ok());
  CHECK(b.g.value(x).shape == Shape{1, 4, 4, 2});
  CHECK(b.g.value(x).onnx_shape == Shape{1, 2, 4, 4});
  CHECK(b.g.value(b.g.outputs[0]).shape == Shape{1, 3, 3, 3});
  CHECK(b.g.value(b.g.outputs[0]).onnx_shape == Shape{1, 3, 3, 3});
  const TensorData& w = *b.g.value(b.g.node(0).inputs[1]).data;
  CHECK(w.dims == Shape{3, 1, 2, 2});
  // OIHW index (o, i, 0, k) = o*4 + i*2 + k  ->  OHWI (o, 0, k, i).
  CHECK(w.floats == std::vector<float>{0, 2, 1, 3, 4, 6, 5, 7, 8, 10, 9, 11});
  const TensorData& wd = *b.g.value(b.g.node(1).inputs[1]).data;
  CHECK(wd.dims == Shape{2, 1, 3});
  CHECK(wd.floats == std::vector<float>{0, 2, 4, 1, 3, 5});
}

}  // namespace
}  // namespace egp::test

// Folding passes: constant folding (incl. int64 shape arithmetic), Identity removal, BN into
// conv, zero Pad into conv and into max-pool.
#include <doctest/doctest.h>

#include <cmath>

#include "converter/onnx/shape_inference.h"
#include "converter/passes/passes.h"
#include "tests/converter/converter_test_util.h"
#include "tests/converter/graph_builder.h"

namespace egp::test {
namespace {

using convert::Graph;
using convert::Node;
using convert::Shape;
using convert::ValueId;

const std::vector<std::string> kShapeOps = {"Constant", "ConstantOfShape", "Concat", "Reshape", "Slice", "Transpose", "Cast"};

std::vector<int> nodes_of(const Graph& g, const std::string& qualified) {
  std::vector<int> out;
  for (int n = 0; n < g.node_count(); ++n) {
    if (!g.node(n).dead && g.node(n).qualified_type() == qualified) out.push_back(n);
  }
  return out;
}

TEST_CASE("fold_constants: torch's opset-13 F.pad subgraphs disappear, the Pads stay") {
  Graph graph;
  REQUIRE(load_graph(pass_model("conv_swish_op13"), "", &graph).ok());
  CHECK(count_onnx(graph, kShapeOps) >= 4 * 14);  // each F.pad: ~15 nodes of int64 shape math
  REQUIRE(convert::run_pipeline(graph, convert::default_pipeline(), "fold_constants").ok());
  CHECK(count_onnx(graph, kShapeOps) == 0);
  CHECK(count_ops(graph, "Pad") == 4);
  CHECK(count_ops(graph, "Conv") == 4);
}

TEST_CASE("fold_constants: BiFPN fusion weights fold to relu(w) / (sum relu(w) + 1e-4) scalars") {
  for_both_opsets("fusion_upsample", "fold_constants", [](Graph& graph) {
    CHECK(count_onnx(graph, {"Relu", "ReduceSum", "Div", "Gather", "Constant"}) == 0);
    // w = [0.7, -0.3]: relu clamps the second, so the scalars are 0.7 / 0.7001 and 0.
    std::vector<float> scalars;
    for (int m : nodes_of(graph, "Mul")) {
      for (ValueId in : graph.node(m).inputs) {
        const convert::Value& v = graph.value(in);
        if (v.is_constant() && v.data->numel() == 1) scalars.push_back(v.data->floats[0]);
      }
    }
    REQUIRE(scalars.size() == 2);
    CHECK(scalars[0] == doctest::Approx(0.7 / (0.7 + 1e-4)).epsilon(1e-6));
    CHECK(scalars[1] == 0.0f);
  });
}

TEST_CASE("fold_constants: int64 shape arithmetic (Shape, Gather, Mul, Unsqueeze, Concat, Slice, Cast, Squeeze)") {
  GraphBuilder b(13);
  const ValueId x = b.input("x", {1, 3, 128, 64});
  const ValueId s = b.op("Shape", {x}, "s");
  const ValueId h = b.op("Gather", {s, b.ints("two", {}, {2})}, "h", {}, {{"axis", 0}});
  const ValueId hw = b.op("Mul", {h, b.op("Gather", {s, b.ints("three", {}, {3})}, "w", {}, {{"axis", 0}})}, "hw");
  const ValueId u = b.op("Unsqueeze", {hw, b.ints("axes0", {1}, {0})}, "u");
  const ValueId target = b.op("Concat", {b.ints("lead", {2}, {1, 3}), u}, "target", {}, {{"axis", 0}});
  const ValueId r = b.op("Reshape", {x, target}, "r");
  const ValueId rev = b.op("Slice", {s, b.ints("st", {1}, {-1}), b.ints("en", {1}, {-1000000}), b.ints("ax", {1}, {0}),
                                       b.ints("sp", {1}, {-1})},
                             "rev");
  const ValueId f = b.op("Cast", {rev}, "f", {}, {{"to", 1}});
  const ValueId sq = b.op("Squeeze", {b.op("Unsqueeze", {r, b.ints("axes3", {1}, {3})}, "r4"), b.ints("axes3b", {1}, {3})}, "sq");
  b.g.outputs = {sq};
  REQUIRE(convert::infer_graph(b.g).ok());
  REQUIRE(convert::fold_constants(b.g).ok());
  REQUIRE(b.g.sort_topologically().ok());
  CHECK(b.g.value(target).is_constant());
  CHECK(b.g.value(target).data->ints == std::vector<int64_t>{1, 3, 8192});
  CHECK(b.g.value(r).shape == Shape{1, 3, 8192});
  CHECK(b.g.value(sq).shape == Shape{1, 3, 8192});
  REQUIRE(b.g.value(f).is_constant());
  CHECK(b.g.value(f).data->floats == std::vector<float>{64, 128, 3, 1});
  // Only the data-carrying ops are left.
  CHECK(count_onnx(b.g, {"Shape", "Gather", "Mul", "Concat", "Slice", "Cast"}) == 0);
  CHECK(count_ops(b.g, "Reshape") == 1);
  CHECK(count_ops(b.g, "Unsqueeze") == 1);
  CHECK(count_ops(b.g, "Squeeze") == 1);
}

TEST_CASE("remove_identity: Identity chains and all-zero Pads go, graph output names survive") {
  GraphBuilder b(9);
  const ValueId x = b.input("x", {1, 4, 8, 8});
  const ValueId a = b.op("Relu", {x}, "a");
  const ValueId p = b.op("Pad", {a}, "p", {{"pads", {0, 0, 0, 0, 0, 0, 0, 0}}});
  const ValueId i1 = b.op("Identity", {p}, "i1");
  const ValueId out = b.op("Identity", {i1}, "out");
  b.g.outputs = {out};
  REQUIRE(convert::infer_graph(b.g).ok());
  REQUIRE(convert::remove_identity(b.g).ok());
  REQUIRE(b.g.sort_topologically().ok());
  REQUIRE(b.g.node_count() == 1);
  CHECK(b.g.node(0).op_type == "Relu");
  CHECK(b.g.node(0).outputs[0] == out);
  CHECK(b.g.outputs[0] == out);
  CHECK(b.g.value(out).name == "out");
}

TEST_CASE("fold_batch_norm: every BatchNormalization of a --keep-bn style export folds into its conv") {
  for_both_opsets("conv_bn", "remove_identity", [](Graph& graph) {
    CHECK(count_ops(graph, "BatchNormalization") == 3);
    REQUIRE(convert::run_pipeline(graph, {{"fold_batch_norm", convert::fold_batch_norm}}).ok());
    CHECK(count_ops(graph, "BatchNormalization") == 0);
    CHECK(count_ops(graph, "Conv") == 3);
    for (int c : nodes_of(graph, "Conv")) CHECK(graph.node(c).inputs.size() == 3);  // bias added
  });
}

TEST_CASE("fold_pad_into_conv: SAME F.pad amounts become the conv's explicit pads") {
  for_both_opsets("conv_swish", "fold_pad_into_conv", [](Graph& graph) {
    CHECK(count_onnx(graph, {"Pad"}) == 0);
    std::vector<std::vector<int64_t>> pads;
    for (int n = 0; n < graph.node_count(); ++n) {
      if (graph.node(n).is_egp_conv()) pads.push_back(graph.node(n).attr_ints("pads"));
    }
    // 3x3/1 -> (1,1,1,1); 3x3/2 on 128 -> (0,0,1,1); depthwise 5x5/1 -> (2,2,2,2); 1x1 -> 0 (its Pad was a no-op).
    CHECK(pads == std::vector<std::vector<int64_t>>{{1, 1, 1, 1}, {0, 0, 1, 1}, {2, 2, 2, 2}, {0, 0, 0, 0}});
    CHECK(count_ops(graph, "egp.DepthwiseConv2D") == 1);
    CHECK(count_ops(graph, "egp.Conv2D") == 3);
  });
}

TEST_CASE("fold_pad_into_max_pool: F.pad + MaxPool is a ZERO-padded pool, a padded MaxPool stays NEG_INF") {
  for_both_opsets("zero_pad_max_pool", "fold_pad_into_max_pool", [](Graph& graph) {
    CHECK(count_onnx(graph, {"Pad"}) == 0);
    const std::vector<int> pools = nodes_of(graph, "egp.MaxPool2D");
    REQUIRE(pools.size() == 2);
    const Node& zero = graph.node(pools[0]);
    const Node& own = graph.node(pools[1]);
    CHECK(zero.attr_int("pad_value", -1) == static_cast<int64_t>(convert::PadValue::kZero));
    CHECK(zero.attr_ints("pads") == std::vector<int64_t>{0, 0, 1, 1});
    CHECK(own.attr_int("pad_value", -1) == static_cast<int64_t>(convert::PadValue::kNegInf));
    CHECK(own.attr_ints("pads") == std::vector<int64_t>{1, 1, 1, 1});
  });
}

}  // namespace
}  // namespace egp::test

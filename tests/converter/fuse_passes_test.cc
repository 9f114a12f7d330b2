// Fusion passes: swish into convs (or a standalone Swish), conv + Sigmoid (SE gate), and the
// BiFPN weighted sum with its absorbed Upsample / zero-padded max-pool.
#include <doctest/doctest.h>

#include "converter/passes/passes.h"
#include "tests/converter/converter_test_util.h"

namespace egp::test {
namespace {

using convert::Activation;
using convert::FuseInput;
using convert::Graph;
using convert::Node;
using convert::Shape;

std::vector<const Node*> egp_nodes(const Graph& g, const char* type) {
  std::vector<const Node*> out;
  for (int n = 0; n < g.node_count(); ++n) {
    if (!g.node(n).dead && g.node(n).is_egp(type)) out.push_back(&g.node(n));
  }
  return out;
}

TEST_CASE("fuse_swish: x * sigmoid(x) after a conv becomes activation SWISH on the conv") {
  for_both_opsets("conv_swish", "fuse_swish", [](Graph& graph) {
    CHECK(count_onnx(graph, {"Sigmoid", "Mul"}) == 0);
    CHECK(count_ops(graph, "egp.Swish") == 0);
    std::vector<Activation> acts;
    for (int n = 0; n < graph.node_count(); ++n) {
      if (graph.node(n).is_egp_conv()) acts.push_back(graph.node(n).activation());
    }
    CHECK(acts == std::vector<Activation>{Activation::kSwish, Activation::kSwish, Activation::kSwish, Activation::kNone});
    // The fused conv writes the Mul's output value.
    CHECK(graph.value(graph.outputs[0]).name == "out");
  });
}

TEST_CASE("fuse_swish: a swish whose input is not a conv becomes one Swish op") {
  Graph graph;
  REQUIRE(load_graph(pass_model("fusion_upsample_op9"), "fuse_swish", &graph).ok());
  REQUIRE(count_ops(graph, "egp.Swish") == 1);
  CHECK(count_onnx(graph, {"Sigmoid"}) == 0);
  CHECK(count_ops(graph, "Add") == 1);
}

TEST_CASE("fuse_conv_activation: the SE gate's Sigmoid fuses into the excite conv") {
  for_both_opsets("se_block", "fuse_conv_activation", [](Graph& graph) {
    CHECK(count_onnx(graph, {"Sigmoid"}) == 0);
    int sigmoid_convs = 0, swish_convs = 0;
    for (int n = 0; n < graph.node_count(); ++n) {
      const Node& node = graph.node(n);
      if (!node.is_egp_conv()) continue;
      sigmoid_convs += node.activation() == Activation::kSigmoid;
      swish_convs += node.activation() == Activation::kSwish;
    }
    CHECK(sigmoid_convs == 1);
    CHECK(swish_convs == 4);  // stem, expand, depthwise, reduce
    // After the whole pipeline the gate is an egp Mul(x, gate[1,1,1,C]).
    REQUIRE(convert::run_pipeline(graph, convert::default_pipeline()).ok());
    const auto muls = egp_nodes(graph, convert::egp_op::kMul);
    REQUIRE(muls.size() == 1);
    CHECK(graph.value(muls[0]->inputs[0]).shape == Shape{1, 64, 64, 32});
    CHECK(graph.value(muls[0]->inputs[1]).shape == Shape{1, 1, 1, 32});
    CHECK(count_ops(graph, "egp.Add") == 1);
    CHECK(count_ops(graph, "egp.GlobalAveragePool") == 1);
  });
}

TEST_CASE("fuse_weighted_sum: w0*a + w1*up(b) then swish is one WeightedSum reading b before the upsample") {
  for_both_opsets("fusion_upsample", "fuse_weighted_sum", [](Graph& graph) {
    const auto sums = egp_nodes(graph, convert::egp_op::kWeightedSum);
    REQUIRE(sums.size() == 1);
    const Node& ws = *sums[0];
    CHECK(ws.attr_ints("transforms") ==
          std::vector<int64_t>{static_cast<int64_t>(FuseInput::kIdentity), static_cast<int64_t>(FuseInput::kUpsample2x)});
    const std::vector<float> w = ws.attr_floats("weights");
    REQUIRE(w.size() == 2);
    CHECK(w[0] == doctest::Approx(0.7 / 0.7001).epsilon(1e-6));
    CHECK(w[1] == 0.0f);
    CHECK(ws.activation() == Activation::kSwish);
    CHECK(graph.value(ws.inputs[0]).shape == Shape{1, 8, 64, 64});
    CHECK(graph.value(ws.inputs[1]).shape == Shape{1, 8, 32, 32});
    CHECK(count_ops(graph, "egp.Upsample") == 0);
    CHECK(count_ops(graph, "egp.Swish") == 0);
    CHECK(count_onnx(graph, {"Add", "Mul"}) == 0);
  });
}

TEST_CASE("fuse_weighted_sum: a zero-padded SAME 3x3/2 max-pool input is absorbed as MAXPOOL3X3S2") {
  for_both_opsets("fusion_pool", "fuse_weighted_sum", [](Graph& graph) {
    const auto sums = egp_nodes(graph, convert::egp_op::kWeightedSum);
    REQUIRE(sums.size() == 1);
    const Node& ws = *sums[0];
    CHECK(ws.attr_ints("transforms") == std::vector<int64_t>{0, 0, static_cast<int64_t>(FuseInput::kMaxPool3x3s2)});
    const std::vector<float> w = ws.attr_floats("weights");
    REQUIRE(w.size() == 3);
    CHECK(w[0] == doctest::Approx(1.0 / 3.5001).epsilon(1e-6));
    CHECK(w[1] == doctest::Approx(0.5 / 3.5001).epsilon(1e-6));
    CHECK(w[2] == doctest::Approx(2.0 / 3.5001).epsilon(1e-6));
    CHECK(graph.value(ws.inputs[2]).shape == Shape{1, 8, 128, 128});
    CHECK(count_ops(graph, "egp.MaxPool2D") == 0);
  });
}

}  // namespace
}  // namespace egp::test

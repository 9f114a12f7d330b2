// Head passes on a two-level head laid out like the network's: classification sigmoid into the
// level convs, translation xy + z merge, and the Transpose/Reshape/Concat turned into views.
#include <doctest/doctest.h>

#include <algorithm>

#include "converter/onnx/shape_inference.h"
#include "converter/passes/passes.h"
#include "tests/converter/converter_test_util.h"

namespace egp::test {
namespace {

using convert::Activation;
using convert::Graph;
using convert::Node;
using convert::Shape;
using convert::ValueId;

ValueId output_named(const Graph& g, const std::string& name) {
  for (ValueId v : g.outputs) {
    if (g.value(v).name == name) return v;
  }
  FAIL("no graph output " << name);
  return convert::kNoValue;
}

TEST_CASE("fuse_classification_sigmoid: the sigmoid after the level concat moves into the class convs") {
  for (const std::string name : {"tiny_head_op9", "tiny_head_op13"}) {
    CAPTURE(name);
    Graph graph;
    REQUIRE(load_graph(pass_model(name), "fuse_classification_sigmoid", &graph).ok());
    CHECK(count_onnx(graph, {"Sigmoid"}) == 0);
    int sigmoid_convs = 0;
    for (int n = 0; n < graph.node_count(); ++n) {
      const Node& node = graph.node(n);
      if (node.is_egp_conv() && node.activation() == Activation::kSigmoid) {
        ++sigmoid_convs;
        CHECK(node.name.find("/cls/") != std::string::npos);
      }
    }
    CHECK(sigmoid_convs == 2);
    // The concat now writes the output named "classification".
    const int producer = graph.producer(output_named(graph, "classification"));
    REQUIRE(producer >= 0);
    CHECK(graph.node(producer).is_onnx("Concat"));
  }
}

TEST_CASE("merge_translation_head: xy (18) and z (9) become one 27-channel conv per level") {
  for (const std::string name : {"tiny_head_op9", "tiny_head_op13"}) {
    CAPTURE(name);
    Graph graph;
    REQUIRE(load_graph(pass_model(name), "merge_translation_head", &graph).ok());
    int merged = 0, grouped = 0;
    for (int n = 0; n < graph.node_count(); ++n) {
      const Node& node = graph.node(n);
      if (!node.is_egp(convert::egp_op::kConv2D)) continue;
      const Shape& out = graph.value(node.outputs[0]).shape;
      if (out[1] == 27) {
        ++merged;
        CHECK(graph.value(node.inputs[1]).shape == Shape{27, 16, 1, 1});
      }
      if (node.attr_int("groups", 1) == 8) {
        ++grouped;  // the two depthwise convs, two outputs per group
        CHECK(out[1] == 16);
        CHECK(graph.value(node.inputs[1]).shape == Shape{16, 1, 3, 3});
      }
    }
    CHECK(merged == 2);
    CHECK(grouped == 2);
    // Per level: box dw+pw, class dw+pw, translation grouped+merged; plus the two level convs.
    CHECK(count_ops(graph, "egp.Conv2D") + count_ops(graph, "egp.DepthwiseConv2D") == 14);
  }
}

TEST_CASE("merge_translation_head: pointwise convs on a shared input merge with rows interleaved per anchor") {
  // x -> pw_xy (18 ch) / pw_z (9 ch) -> Transpose -> Reshape [1,-1,2] / [1,-1,1] -> Concat(axis 2).
  Graph g;
  g.opset = 13;
  convert::Value xv;
  xv.name = "x";
  xv.shape = {1, 4, 2, 2};
  xv.has_shape = true;
  const ValueId x = g.add_value(xv);
  g.inputs = {x};
  auto add = [&](const std::string& type, std::vector<ValueId> in, const std::string& out) {
    Node n;
    n.name = "/" + out;
    n.op_type = type;
    n.inputs = std::move(in);
    convert::Value v;
    v.name = out;
    n.outputs = {g.add_value(v)};
    const int index = g.add_node(std::move(n));
    return index;
  };
  std::vector<float> wxy(18 * 4), wz(9 * 4), bxy(18), bz(9);
  for (size_t i = 0; i < wxy.size(); ++i) wxy[i] = static_cast<float>(i);
  for (size_t i = 0; i < wz.size(); ++i) wz[i] = 1000.0f + static_cast<float>(i);
  for (size_t i = 0; i < bxy.size(); ++i) bxy[i] = static_cast<float>(i);
  for (size_t i = 0; i < bz.size(); ++i) bz[i] = 100.0f + static_cast<float>(i);
  auto constant = [&](const std::string& name, Shape dims, std::vector<float> v) {
    return g.add_constant(name, convert::TensorData::from_floats(std::move(dims), std::move(v)));
  };
  const int pxy = add("Conv", {x, constant("wxy", {18, 4, 1, 1}, wxy), constant("bxy", {18}, bxy)}, "pxy");
  const int pz = add("Conv", {x, constant("wz", {9, 4, 1, 1}, wz), constant("bz", {9}, bz)}, "pz");
  std::vector<ValueId> parts;
  for (auto [conv, k] : std::vector<std::pair<int, int64_t>>{{pxy, 2}, {pz, 1}}) {
    const int t = add("Transpose", {g.node(conv).outputs[0]}, g.value(g.node(conv).outputs[0]).name + "_t");
    g.mutable_node(t).set_ints("perm", {0, 2, 3, 1});
    const ValueId shape = g.add_constant("shape", convert::TensorData::from_ints({3}, {1, -1, k}));
    parts.push_back(g.node(add("Reshape", {g.node(t).outputs[0], shape}, g.value(g.node(conv).outputs[0]).name + "_r")).outputs[0]);
  }
  const int cat = add("Concat", parts, "translation_raw");
  g.mutable_node(cat).set_int("axis", 2);
  g.outputs = {g.node(cat).outputs[0]};
  REQUIRE(convert::infer_graph(g).ok());
  REQUIRE(convert::lower_layer_ops(g).ok());
  REQUIRE(convert::merge_translation_head(g).ok());
  REQUIRE(g.sort_topologically().ok());
  REQUIRE(count_ops(g, "egp.Conv2D") == 1);
  const Node* merged = nullptr;
  for (int n = 0; n < g.node_count(); ++n) {
    if (g.node(n).is_egp(convert::egp_op::kConv2D)) merged = &g.node(n);
  }
  REQUIRE(merged != nullptr);
  CHECK(merged->inputs[0] == x);
  const convert::TensorData& w = *g.value(merged->inputs[1]).data;
  const convert::TensorData& b = *g.value(merged->inputs[2]).data;
  REQUIRE(w.dims == Shape{27, 4, 1, 1});
  for (int a = 0; a < 9; ++a) {
    for (int c = 0; c < 4; ++c) {
      CHECK(w.floats[(a * 3 + 0) * 4 + c] == wxy[(a * 2 + 0) * 4 + c]);
      CHECK(w.floats[(a * 3 + 1) * 4 + c] == wxy[(a * 2 + 1) * 4 + c]);
      CHECK(w.floats[(a * 3 + 2) * 4 + c] == wz[a * 4 + c]);
    }
    CHECK(b.floats[a * 3 + 0] == bxy[a * 2]);
    CHECK(b.floats[a * 3 + 1] == bxy[a * 2 + 1]);
    CHECK(b.floats[a * 3 + 2] == bz[a]);
  }
  CHECK(g.value(g.outputs[0]).shape == Shape{1, 36, 3});
  CHECK(count_onnx(g, {"Concat"}) == 0);
}

TEST_CASE("head_output_views: level convs write straight into their slice of the flat outputs") {
  for (const std::string name : {"tiny_head_op9", "tiny_head_op13"}) {
    CAPTURE(name);
    Graph graph;
    REQUIRE(load_graph(pass_model(name), "all", &graph).ok());
    CHECK(count_onnx(graph, {"Transpose", "Reshape", "Concat"}) == 0);
    // Levels are 16x16 and 8x8 with 9 anchors.
    const std::vector<std::pair<std::string, int64_t>> heads = {{"regression", 4}, {"classification", 1}, {"translation_raw", 3}};
    for (const auto& entry : heads) {
      const std::string& head = entry.first;  // not a structured binding: clang 14 cannot capture those
      const int64_t k = entry.second;
      CAPTURE(head);
      const ValueId out = output_named(graph, head);
      CHECK(graph.value(out).flat);
      CHECK(graph.value(out).shape == Shape{1, (256 + 64) * 9, k});
      CHECK(graph.producer(out) == -1);
      std::vector<int64_t> offsets;
      for (ValueId v = 0; v < graph.value_count(); ++v) {
        if (graph.value(v).view_of == out && graph.producer(v) >= 0) {
          offsets.push_back(graph.value(v).view_offset);
          CHECK(graph.value(v).shape[3] == 9 * k);  // NHWC [1,H,W,9K]
        }
      }
      std::sort(offsets.begin(), offsets.end());
      CHECK(offsets == std::vector<int64_t>{0, 256 * 9 * k});
    }
    const ValueId feat = output_named(graph, "feat");
    CHECK(graph.value(feat).shape == Shape{1, 16, 16, 8});
    CHECK(graph.value(feat).onnx_shape == Shape{1, 8, 16, 16});
    CHECK(graph.outputs.size() == 4);
  }
}

}  // namespace
}  // namespace egp::test

// Head passes on a two-level head laid out like the network's: classification sigmoid into the
// level convs, translation xy + z merge, and the Transpose/Reshape/Concat turned into views.
#include <doctest/doctest.h>

#include <algorithm>

#include "converter/onnx/shape_inference.h"
#include "converter/passes/passes.h"
#include "tests/converter/converter_test_util.h"
#include "tests/converter/graph_builder.h"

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
  for_both_opsets("tiny_head", "fuse_classification_sigmoid", [](Graph& graph) {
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
  });
}

TEST_CASE("merge_translation_head: xy (18) and z (9) become one 27-channel conv per level") {
  for_both_opsets("tiny_head", "merge_translation_head", [](Graph& graph) {
    int merged = 0, merged_depthwise = 0;
    for (int n = 0; n < graph.node_count(); ++n) {
      const Node& node = graph.node(n);
      if (node.dead) continue;
      const Shape& out = graph.value(node.outputs[0]).shape;
      if (node.is_egp(convert::egp_op::kConv2D)) {
        CHECK(node.attr_int("groups", 1) == 1);  // no grouped conv is left
        if (out[1] == 27) {
          ++merged;
          CHECK(graph.value(node.inputs[1]).shape == Shape{27, 16, 1, 1});
          // It reads the merged depthwise, and is its only reader.
          const int producer = graph.producer(node.inputs[0]);
          REQUIRE(producer >= 0);
          CHECK(graph.node(producer).attr_int("multiplier", 1) == 2);
          CHECK(graph.consumers(node.inputs[0]) == std::vector<int>{n});
        }
      }
      if (node.is_egp(convert::egp_op::kDepthwiseConv2D) && node.attr_int("multiplier", 1) == 2) {
        ++merged_depthwise;  // xy's and z's depthwise, blocked
        CHECK(out[1] == 16);
        CHECK(graph.value(node.inputs[0]).shape[1] == 8);
        CHECK(graph.value(node.inputs[1]).shape == Shape{16, 1, 3, 3});
      }
    }
    CHECK(merged == 2);
    CHECK(merged_depthwise == 2);
    // Per level: box dw+pw, class dw+pw, translation merged dw+pw; plus the two level convs.
    CHECK(count_ops(graph, "egp.Conv2D") == 8);
    CHECK(count_ops(graph, "egp.DepthwiseConv2D") == 6);
  });
}

// x -> [dw_xy] -> pw_xy (18 ch) / [dw_z] -> pw_z (9 ch) -> Transpose -> Reshape [1,-1,2] / [1,-1,1]
// -> Concat(axis 2), with distinct recognisable weights; the depthwise convs (xy's with a bias,
// z's without) only when `depthwise`.
struct HeadGraph {
  Graph g;
  ValueId x;
  std::vector<float> wxy, wz, bxy, bz, dxy, dz, dbxy;
};

void make_head_graph(bool depthwise, HeadGraph* h) {
  GraphBuilder b(13);
  h->x = b.input("x", {1, 4, 2, 2});
  auto filled = [](size_t n, float base) {
    std::vector<float> v(n);
    for (size_t i = 0; i < n; ++i) v[i] = base + static_cast<float>(i);
    return v;
  };
  h->wxy = filled(18 * 4, 0.0f);
  h->wz = filled(9 * 4, 1000.0f);
  h->bxy = filled(18, 0.0f);
  h->bz = filled(9, 100.0f);
  h->dxy = filled(4 * 9, 2000.0f);
  h->dz = filled(4 * 9, 3000.0f);
  h->dbxy = filled(4, 4000.0f);
  ValueId in_xy = h->x, in_z = h->x;
  if (depthwise) {
    in_xy = b.op("Conv", {h->x, b.floats("dxy", {4, 1, 3, 3}, h->dxy), b.floats("dbxy", {4}, h->dbxy)}, "dxy",
                 {{"pads", {1, 1, 1, 1}}}, {{"group", 4}});
    in_z = b.op("Conv", {h->x, b.floats("dz", {4, 1, 3, 3}, h->dz)}, "dz", {{"pads", {1, 1, 1, 1}}}, {{"group", 4}});
  }
  const ValueId pxy = b.op("Conv", {in_xy, b.floats("wxy", {18, 4, 1, 1}, h->wxy), b.floats("bxy", {18}, h->bxy)}, "pxy");
  const ValueId pz = b.op("Conv", {in_z, b.floats("wz", {9, 4, 1, 1}, h->wz), b.floats("bz", {9}, h->bz)}, "pz");
  std::vector<ValueId> parts;
  for (auto [conv, k] : std::vector<std::pair<ValueId, int64_t>>{{pxy, 2}, {pz, 1}}) {
    const std::string name = b.g.value(conv).name;
    const ValueId t = b.op("Transpose", {conv}, name + "_t", {{"perm", {0, 2, 3, 1}}});
    parts.push_back(b.op("Reshape", {t, b.ints("shape", {3}, {1, -1, k})}, name + "_r"));
  }
  b.g.outputs = {b.op("Concat", parts, "translation_raw", {}, {{"axis", 2}})};
  h->g = std::move(b.g);
  Graph& g = h->g;
  REQUIRE(convert::infer_graph(g).ok());
  REQUIRE(convert::lower_layer_ops(g).ok());
  REQUIRE(convert::merge_translation_head(g).ok());
  REQUIRE(g.sort_topologically().ok());
}

const Node& only_live(const Graph& g, const char* egp_type) {
  const Node* found = nullptr;
  for (int n = 0; n < g.node_count(); ++n) {
    if (!g.node(n).dead && g.node(n).is_egp(egp_type)) found = &g.node(n);
  }
  REQUIRE(found != nullptr);
  REQUIRE(count_ops(g, std::string("egp.") + egp_type) == 1);
  return *found;
}

TEST_CASE("merge_translation_head: pointwise convs on a shared input merge with rows interleaved per anchor") {
  HeadGraph h;
  make_head_graph(false, &h);
  const Graph& g = h.g;
  const Node& merged = only_live(g, convert::egp_op::kConv2D);
  CHECK(merged.inputs[0] == h.x);
  const convert::TensorData& w = *g.value(merged.inputs[1]).data;
  const convert::TensorData& b = *g.value(merged.inputs[2]).data;
  REQUIRE(w.dims == Shape{27, 4, 1, 1});
  for (int a = 0; a < 9; ++a) {
    for (int c = 0; c < 4; ++c) {
      CHECK(w.floats[(a * 3 + 0) * 4 + c] == h.wxy[(a * 2 + 0) * 4 + c]);
      CHECK(w.floats[(a * 3 + 1) * 4 + c] == h.wxy[(a * 2 + 1) * 4 + c]);
      CHECK(w.floats[(a * 3 + 2) * 4 + c] == h.wz[a * 4 + c]);
    }
    CHECK(b.floats[a * 3 + 0] == h.bxy[a * 2]);
    CHECK(b.floats[a * 3 + 1] == h.bxy[a * 2 + 1]);
    CHECK(b.floats[a * 3 + 2] == h.bz[a]);
  }
  CHECK(g.value(g.outputs[0]).shape == Shape{1, 36, 3});
  CHECK(count_onnx(g, {"Concat"}) == 0);
}

TEST_CASE("merge_translation_head: different depthwise convs become one with multiplier 2, blocked, and the pointwise reads it") {
  HeadGraph h;
  make_head_graph(true, &h);
  const Graph& g = h.g;
  const Node& dw = only_live(g, convert::egp_op::kDepthwiseConv2D);
  const Node& pw = only_live(g, convert::egp_op::kConv2D);
  CHECK(dw.inputs[0] == h.x);
  CHECK(dw.attr_int("multiplier", 1) == 2);
  CHECK(dw.attr_ints("pads") == std::vector<int64_t>{1, 1, 1, 1});
  CHECK(g.value(dw.outputs[0]).shape == Shape{1, 8, 2, 2});
  // Channel j*4 + c is branch j's channel c: xy's four, then z's four (its missing bias is 0).
  const convert::TensorData& dwt = *g.value(dw.inputs[1]).data;
  REQUIRE(dwt.dims == Shape{8, 1, 3, 3});
  for (int c = 0; c < 4; ++c) {
    for (int t = 0; t < 9; ++t) {
      CHECK(dwt.floats[c * 9 + t] == h.dxy[c * 9 + t]);
      CHECK(dwt.floats[(4 + c) * 9 + t] == h.dz[c * 9 + t]);
    }
  }
  REQUIRE(dw.inputs.size() == 3);
  const convert::TensorData& dwb = *g.value(dw.inputs[2]).data;
  CHECK(dwb.floats == std::vector<float>{4000, 4001, 4002, 4003, 0, 0, 0, 0});
  // The pointwise: rows interleaved per anchor, xy rows reading columns 0..3, z rows 4..7.
  CHECK(pw.inputs[0] == dw.outputs[0]);
  CHECK(g.consumers(dw.outputs[0]) == std::vector<int>{g.producer(pw.outputs[0])});
  const convert::TensorData& w = *g.value(pw.inputs[1]).data;
  REQUIRE(w.dims == Shape{27, 8, 1, 1});
  for (int a = 0; a < 9; ++a) {
    for (int c = 0; c < 4; ++c) {
      for (int k = 0; k < 2; ++k) {
        CHECK(w.floats[(a * 3 + k) * 8 + c] == h.wxy[(a * 2 + k) * 4 + c]);
        CHECK(w.floats[(a * 3 + k) * 8 + 4 + c] == 0.0f);
      }
      CHECK(w.floats[(a * 3 + 2) * 8 + c] == 0.0f);
      CHECK(w.floats[(a * 3 + 2) * 8 + 4 + c] == h.wz[a * 4 + c]);
    }
  }
  CHECK(g.value(g.outputs[0]).shape == Shape{1, 36, 3});
}

TEST_CASE("head_output_views: level convs write straight into their slice of the flat outputs") {
  for_both_opsets("tiny_head", "all", [](Graph& graph) {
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
  });
}

}  // namespace
}  // namespace egp::test

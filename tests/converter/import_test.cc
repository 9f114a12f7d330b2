// Front end: what the importer reads from torch exports at opsets 9 and 13.
#include <doctest/doctest.h>

#include "converter/onnx/onnx_importer.h"
#include "tests/converter/converter_test_util.h"

namespace egp::test {
namespace {

using convert::Graph;

// The ImportInfo of pass model `name`, whose import must succeed into *graph.
convert::ImportInfo import_pass_model(const std::string& name, Graph* graph) {
  convert::ImportInfo info;
  REQUIRE(convert::import_onnx_file(pass_model(name), {}, graph, &info).ok());
  return info;
}

TEST_CASE("import: opset, op counts and static shapes of an opset-9 export") {
  Graph graph;
  const convert::ImportInfo info = import_pass_model("conv_swish_op9", &graph);
  CHECK(info.opset == 9);
  CHECK(info.producer.find("pytorch") == 0);
  CHECK(info.op_counts.at("Conv") == 4);
  CHECK(info.op_counts.at("Pad") == 4);
  CHECK(graph.inputs.size() == 1);
  CHECK(graph.value(graph.inputs[0]).shape == convert::Shape{1, 3, 128, 128});
  REQUIRE(graph.outputs.size() == 1);
  CHECK(graph.value(graph.outputs[0]).name == "out");
  CHECK(graph.value(graph.outputs[0]).shape == convert::Shape{1, 8, 64, 64});
  // Every value has a static shape after import.
  for (int n = 0; n < graph.node_count(); ++n) {
    for (convert::ValueId v : graph.node(n).outputs) CHECK(graph.value(v).has_shape);
  }
}

TEST_CASE("import: opset-13 pads subgraphs are evaluated at import, the Pad sees constant amounts") {
  Graph graph;
  const convert::ImportInfo info = import_pass_model("conv_swish_op13", &graph);
  CHECK(info.opset == 13);
  CHECK(info.op_counts.at("ConstantOfShape") == 4);
  int pads = 0;
  for (int n = 0; n < graph.node_count(); ++n) {
    const convert::Node& node = graph.node(n);
    if (!node.is_onnx("Pad")) continue;
    ++pads;
    CHECK(graph.value(node.inputs[1]).is_constant());
    CHECK(node.attr_ints("pads").size() == 8);
  }
  CHECK(pads == 4);
  // The stride-2 3x3 conv is SAME-padded (0,1 | 0,1): pads [0,0,0,0, 0,0,1,1].
  bool found = false;
  for (int n = 0; n < graph.node_count(); ++n) {
    if (graph.node(n).is_onnx("Pad") && graph.node(n).attr_ints("pads") == std::vector<int64_t>{0, 0, 0, 0, 0, 0, 1, 1}) {
      found = true;
    }
  }
  CHECK(found);
}

TEST_CASE("import: Resize (opset 13) and Upsample (opset 9) get the 2x output size") {
  for_both_opsets("fusion_upsample", "", [](Graph& graph) {
    int resizes = 0;
    for (int n = 0; n < graph.node_count(); ++n) {
      const convert::Node& node = graph.node(n);
      if (node.is_onnx("Resize") || node.is_onnx("Upsample")) {
        ++resizes;
        CHECK(graph.value(node.outputs[0]).shape == convert::Shape{1, 8, 64, 64});
      }
    }
    CHECK(resizes == 1);
  });
}

}  // namespace
}  // namespace egp::test

// The general data-movement path: strided windows over stored bytes (strided_view.h), and what
// lower_data_movement makes of heads the fast path does not match (views where the bytes line
// up, Copy elsewhere). Parity of the same models is in tiny_parity_test.cc.
#include <doctest/doctest.h>

#include "converter/converter.h"
#include "converter/ir/dump.h"
#include "converter/passes/strided_view.h"
#include "tests/converter/converter_test_util.h"

namespace egp::test {
namespace {

using convert::Graph;
using convert::Shape;
using convert::StridedView;
using convert::Value;
using convert::ValueId;

ValueId add_activation(Graph& g, const std::string& name, Shape shape) {
  Value v;
  v.name = name;
  v.shape = std::move(shape);
  v.has_shape = true;
  return g.add_value(std::move(v));
}

TEST_CASE("strided_view: a conv output permuted to NHWC and reshaped per anchor is its stored bytes") {
  Graph g;
  const ValueId conv = add_activation(g, "conv", {1, 36, 8, 8});  // stored [1,8,8,36]
  const StridedView nhwc = convert::transpose_view(convert::whole_value(g, conv), {0, 2, 3, 1});
  StridedView flat;
  REQUIRE(convert::reshape_view(nhwc, {1, 8 * 8 * 9, 4}, &flat));
  CHECK(flat.strides[1] == 4);  // size-1 axes carry no stride
  CHECK(flat.strides[2] == 1);
  Value out;
  out.shape = {1, 8 * 8 * 9, 4};
  CHECK(convert::is_stored_order(g, flat, convert::stored_strides(out)));
  // The same reshape straight from NCHW order is not: the channel axis is innermost in memory.
  StridedView nchw_flat;
  CHECK_FALSE(convert::reshape_view(convert::whole_value(g, conv), {1, 36 * 64}, &nchw_flat));
}

TEST_CASE("strided_view: 5-D anchor view, slice, select and expand compose into one window") {
  Graph g;
  const ValueId conv = add_activation(g, "conv", {1, 36, 4, 4});
  StridedView v;
  // view(1, 9, 4, 4, 4) splits the channel axis, which is contiguous in NHWC: always one window.
  REQUIRE(convert::reshape_view(convert::whole_value(g, conv), {1, 9, 4, 4, 4}, &v));
  CHECK(v.strides == std::vector<int64_t>{0, 4, 1, 144, 36});
  v = convert::transpose_view(v, {0, 3, 4, 1, 2});  // (n, h, w, anchor, k): the stored order
  StridedView flat;
  REQUIRE(convert::reshape_view(v, {1, 144, 4}, &flat));
  Value out;
  out.shape = {1, 144, 4};
  CHECK(convert::is_stored_order(g, flat, convert::stored_strides(out)));
  const StridedView k2 = convert::slice_view(flat, {0, 0, 2}, {1, 1, 1}, {1, 144, 1});
  CHECK(k2.offset == 2);
  CHECK(k2.strides[1] == 4);
  const StridedView anchor0 = convert::select_view(flat, 1, 0);
  CHECK(anchor0.shape == Shape{1, 4});
  const StridedView wide = convert::expand_view(convert::select_view(flat, 2, 0), {3, 1, 144});
  CHECK(wide.strides == std::vector<int64_t>{0, 0, 4});
}

int count_copies(const ConvertReport& r) {
  auto it = r.egp_op_counts.find("Copy");
  return it == r.egp_op_counts.end() ? 0 : it->second;
}

ConvertReport convert_tiny(const std::string& name) {
  ConvertOptions options;
  options.input_path = pass_model(name);
  options.dump = true;
  std::vector<uint8_t> file;
  ConvertReport report;
  const Status s = convert_onnx_to_bytes(options, &file, &report);
  INFO(s.to_string());
  CHECK(s.ok());
  return report;
}

TEST_CASE("lower_data_movement: the network's own head layout keeps the fast path and no Copy") {
  for (const std::string name : {"tiny_head_op9", "tiny_head_op13"}) {
    CAPTURE(name);
    const ConvertReport r = convert_tiny(name);
    CHECK(count_copies(r) == 0);
    for (const std::string out : {"regression", "classification", "translation_raw"}) {
      CHECK(r.dump.find("output " + out + ": fast path") != std::string::npos);
    }
  }
}

TEST_CASE("lower_data_movement: refactored heads take the general path with views where bytes line up") {
  for (const std::string name : {"tiny_head_general_op9", "tiny_head_general_op13"}) {
    CAPTURE(name);
    const ConvertReport r = convert_tiny(name);
    INFO(r.dump);
    // Box and class level convs write their slices (views), also when box is joined with
    // translation and cut out again. torch flattens the nested join (box, (xy, z)) into one
    // Concat, so translation, cut across two of its parts, is copied twice (join, then slice).
    CHECK(r.dump.find("output classification: general path: 2 producers write views, 0 Copy") != std::string::npos);
    CHECK(r.dump.find("output regression: general path: producers write views of the output") != std::string::npos);
    CHECK(r.dump.find("output translation_raw: general path: Copy") != std::string::npos);
    CHECK(count_copies(r) == 2);
    // The class sigmoid after the permute moved into the level convs.
    CHECK(r.egp_op_counts.count("Sigmoid") == 0);
  }
}

TEST_CASE("sink_activations: a sigmoid and an add between two permutes move above them, the permutes cancel") {
  for (const std::string name : {"transpose_pair_op9", "transpose_pair_op13"}) {
    CAPTURE(name);
    const ConvertReport r = convert_tiny(name);
    INFO(r.dump);
    CHECK(count_copies(r) == 0);
    CHECK(r.egp_op_counts.count("Sigmoid") == 0);  // fused into conv a
    CHECK(r.egp_op_counts.at("Add") == 1);         // on the NCHW (stored NHWC) conv outputs
    CHECK(r.egp_op_counts.at("Conv2D") == 3);
  }
}

TEST_CASE("lower_data_movement: layout ops between convs convert without any ONNX op left") {
  for (const std::string name : {"data_movement_op9", "data_movement_op13"}) {
    CAPTURE(name);
    const ConvertReport r = convert_tiny(name);
    CHECK(count_copies(r) >= 6);
    for (const auto& [type, n] : r.egp_op_counts) CHECK(type.rfind("onnx.", 0) != 0);
  }
}

}  // namespace
}  // namespace egp::test

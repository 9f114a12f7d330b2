// Every tiny pass model, converted and run by the reference executor, reproduces PyTorch:
// max|err| <= 1e-4 * max(1, max|ref|) per output.
#include <doctest/doctest.h>

#include "converter/converter.h"
#include "tests/converter/converter_test_util.h"

namespace egp::test {
namespace {

void check_model_parity(const std::string& name) {
  CAPTURE(name);
  ConvertOptions options;
  options.input_path = pass_model(name);
  std::vector<uint8_t> file;
  ConvertReport report;
  const Status converted = convert_onnx_to_bytes(options, &file, &report);
  INFO(converted.to_string());
  REQUIRE(converted.ok());
  std::vector<ParityResult> results;
  const std::string base = options.input_path.substr(0, options.input_path.size() - 5);
  const Status ran = check_parity(file, base, &results);
  INFO(ran.to_string());
  REQUIRE(ran.ok());
  REQUIRE(!results.empty());
  for (const ParityResult& r : results) {
    CAPTURE(r.output);
    CAPTURE(r.max_err);
    CHECK(r.max_err <= r.limit);
  }
}

TEST_CASE("parity: conv + swish with SAME F.pad") {
  check_model_parity("conv_swish_op9");
  check_model_parity("conv_swish_op13");
}
TEST_CASE("parity: zero-padded and -inf padded max-pools") {
  check_model_parity("zero_pad_max_pool_op9");
  check_model_parity("zero_pad_max_pool_op13");
}
TEST_CASE("parity: BiFPN fusion with upsample") {
  check_model_parity("fusion_upsample_op9");
  check_model_parity("fusion_upsample_op13");
}
TEST_CASE("parity: BiFPN fusion with zero-padded pool") {
  check_model_parity("fusion_pool_op9");
  check_model_parity("fusion_pool_op13");
}
TEST_CASE("parity: SE block with residual") {
  check_model_parity("se_block_op9");
  check_model_parity("se_block_op13");
}
TEST_CASE("parity: BatchNormalization kept in the export") {
  check_model_parity("conv_bn_op9");
  check_model_parity("conv_bn_op13");
}
TEST_CASE("parity: two-level heads (views, class sigmoid, merged translation)") {
  check_model_parity("tiny_head_op9");
  check_model_parity("tiny_head_op13");
}
TEST_CASE("parity: the same heads written another way take the general path") {
  check_model_parity("tiny_head_general_op9");
  check_model_parity("tiny_head_general_op13");
}
TEST_CASE("parity: activations moved above a permute, permutes cancelled") {
  check_model_parity("transpose_pair_op9");
  check_model_parity("transpose_pair_op13");
}
TEST_CASE("parity: gather, transpose, concat, split, expand, unsqueeze and flatten between convs") {
  check_model_parity("data_movement_op9");
  check_model_parity("data_movement_op13");
}

}  // namespace
}  // namespace egp::test

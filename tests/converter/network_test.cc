// The full HMD-EgoPose exports (tools/export_test_models.py, in $EGP_MODELS_DIR): every variant
// converts to the same egp graph, and the reference executor reproduces the PyTorch outputs.
#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>

#include "converter/converter.h"
#include "runtime/format/egp_generated.h"
#include "runtime/format/file_header.h"
#include "tests/converter/converter_test_util.h"

namespace egp::test {
namespace {

const std::vector<std::string> kOutputs = {"feat1", "feat2", "feat3", "feat4", "feat5", "regression",
                                           "classification", "rotation", "translation_raw", "hand"};

// What every export of the network becomes: 344 convs minus 2 per level for the translation
// merge (its depthwise pair is one DepthwiseConv2D with multiplier 2), all swishes fused, the 24 BiFPN fusions with their 12 upsamples and 12 pools absorbed;
// the two max-pools left are P6_in and P7_in, which have three readers each.
const std::map<std::string, int> kEgpCounts = {{"Add", 9},           {"Conv2D", 194}, {"DepthwiseConv2D", 140},
                                               {"GlobalAveragePool", 16}, {"MaxPool2D", 2}, {"Mul", 16},
                                               {"WeightedSum", 24}};

struct Converted {
  std::vector<uint8_t> file;
  ConvertReport report;
  std::string base;
};

bool convert_variant(const std::string& name, Converted* out) {
  const std::string path = network_model(name);
  if (path.empty()) return false;
  ConvertOptions options;
  options.input_path = path;
  const Status s = convert_onnx_to_bytes(options, &out->file, &out->report);
  INFO(s.to_string());
  CHECK(s.ok());
  out->base = path.substr(0, path.size() - 5);
  return s.ok();
}

void check_structure(const Converted& c, int size) {
  CHECK(c.report.egp_op_counts == kEgpCounts);
  const fb::Model* model = fb::GetModel(c.file.data() + kFileHeaderSize);
  const auto* tensors = model->tensors();
  std::vector<std::string> names;
  for (int t : *model->outputs()) names.push_back(tensors->Get(t)->name()->str());
  CHECK(names == kOutputs);
  // Head outputs: [1,N,K] with levels at anchor offsets sum_{l<L} (size/2^(l+3))^2 * 9.
  std::vector<int64_t> anchor_offsets;
  int64_t anchors = 0;
  for (int level = 3; level <= 7; ++level) {
    anchor_offsets.push_back(anchors);
    const int64_t side = size >> level;
    anchors += side * side * 9;
  }
  const std::map<std::string, int> components = {{"regression", 4}, {"classification", 1}, {"rotation", 3},
                                                 {"translation_raw", 3}, {"hand", 63}};
  for (uint32_t o = 5; o < model->outputs()->size(); ++o) {
    const int t = model->outputs()->Get(o);
    const fb::Tensor* out = tensors->Get(t);
    const std::string name = out->name()->str();
    const int k = components.at(name);
    CAPTURE(name);
    CHECK(out->layout() == fb::Layout::FLAT);
    CHECK(std::vector<int>(out->shape()->begin(), out->shape()->end()) == std::vector<int>{1, static_cast<int>(anchors), k});
    std::vector<int64_t> offsets;
    for (uint32_t v = 0; v < tensors->size(); ++v) {
      if (tensors->Get(v)->view_of() == t) offsets.push_back(tensors->Get(v)->view_offset() / k);
    }
    std::sort(offsets.begin(), offsets.end());
    CHECK(offsets == anchor_offsets);
  }
  // feat1..5: NHWC [1,H,W,64] with onnx_shape [1,64,H,W].
  for (uint32_t o = 0; o < 5; ++o) {
    const fb::Tensor* f = tensors->Get(model->outputs()->Get(o));
    const int side = size >> (o + 3);
    CHECK(std::vector<int>(f->shape()->begin(), f->shape()->end()) == std::vector<int>{1, side, side, 64});
    CHECK(std::vector<int>(f->onnx_shape()->begin(), f->onnx_shape()->end()) == std::vector<int>{1, 64, side, side});
  }
}

void check_network_parity(const Converted& c) {
  std::vector<ParityResult> results;
  const Status s = check_parity(c.file, c.base, &results);
  INFO(s.to_string());
  REQUIRE(s.ok());
  CHECK(results.size() == kOutputs.size());
  std::string summary;
  for (const ParityResult& r : results) {
    CAPTURE(r.output);
    CAPTURE(r.max_err);
    CAPTURE(r.limit);
    CHECK(r.max_err <= r.limit);
    char line[96];
    std::snprintf(line, sizeof(line), " %s %.2g/%.2g", r.output.c_str(), r.max_err, r.limit);
    summary += line;
  }
  MESSAGE(c.base << " max|err|/limit:" << summary);
}

#define EGP_NETWORK_CONVERTS(base, size)            \
  TEST_CASE("network: " base " converts") {         \
    Converted c;                                    \
    if (convert_variant(base, &c)) check_structure(c, size); \
  }

EGP_NETWORK_CONVERTS("egopose_op10_256", 256)
EGP_NETWORK_CONVERTS("egopose_op11_256", 256)
EGP_NETWORK_CONVERTS("egopose_op12_256", 256)
EGP_NETWORK_CONVERTS("egopose_op14_256", 256)
EGP_NETWORK_CONVERTS("egopose_op15_256", 256)
EGP_NETWORK_CONVERTS("egopose_op16_256", 256)
EGP_NETWORK_CONVERTS("egopose_op17_256", 256)
EGP_NETWORK_CONVERTS("egopose_op17_256_bn", 256)
EGP_NETWORK_CONVERTS("egopose_op13_384", 384)

TEST_CASE("network: egopose_op9_256 converts, is no larger than the ONNX file, and matches PyTorch") {
  Converted c;
  if (!convert_variant("egopose_op9_256", &c)) return;
  check_structure(c, 256);
  CHECK(c.report.onnx_op_counts.at("Conv") == 344);
  CHECK(c.report.onnx_op_counts.at("Pad") == 328);
  CHECK(c.report.egp_file_bytes <= c.report.onnx_file_bytes);
  check_network_parity(c);
}

TEST_CASE("network: egopose_op13_256 converts and matches PyTorch") {
  Converted c;
  if (!convert_variant("egopose_op13_256", &c)) return;
  check_structure(c, 256);
  check_network_parity(c);
}

TEST_CASE("network: egopose_op11_256_bn (BatchNormalization kept) converts and matches PyTorch") {
  Converted c;
  if (!convert_variant("egopose_op11_256_bn", &c)) return;
  CHECK(c.report.onnx_op_counts.count("BatchNormalization") == 1);
  check_structure(c, 256);
  check_network_parity(c);
}

TEST_CASE("network: egopose_op9_384 converts and matches PyTorch") {
  Converted c;
  if (!convert_variant("egopose_op9_384", &c)) return;
  check_structure(c, 384);
  check_network_parity(c);
}

}  // namespace
}  // namespace egp::test

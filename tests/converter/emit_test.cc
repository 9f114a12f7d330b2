// Emission: the file layout of file_header.h, the flatbuffer contract (names, NHWC shapes,
// onnx_shape, views), buffer alignment and deduplication, and the atomic write.
#include <doctest/doctest.h>

#include <cstring>
#include <filesystem>
#include <set>

#include "base/half_float.h"
#include "converter/converter.h"
#include "runtime/format/egp_generated.h"
#include "runtime/format/file_header.h"
#include "tests/converter/converter_test_util.h"

namespace egp::test {
namespace {

namespace fs = std::filesystem;

std::vector<uint8_t> convert_to_bytes(const std::string& path, ConvertReport* report,
                                      WeightPrecision precision = WeightPrecision::kFp32) {
  ConvertOptions options;
  options.input_path = path;
  options.precision = precision;
  std::vector<uint8_t> bytes;
  const Status s = convert_onnx_to_bytes(options, &bytes, report);
  INFO(s.to_string());
  REQUIRE(s.ok());
  return bytes;
}

// The schema version in the header and in the flatbuffer of a converted pass model.
uint32_t stamped_version(const std::string& model, ConvertReport* report) {
  const std::vector<uint8_t> file = convert_to_bytes(pass_model(model), report);
  FileHeader h;
  REQUIRE(decode_file_header(file.data(), file.size(), &h));
  CHECK(fb::GetModel(file.data() + h.graph_offset)->schema_version() == h.schema_version);
  return h.schema_version;
}

TEST_CASE("emit: a file is stamped with the lowest schema version that has every op it uses") {
  ConvertReport copy, plain;
  CHECK(stamped_version("tiny_head_general_op13", &copy) == kSchemaVersionCopy);
  CHECK(copy.egp_op_counts.count("Copy") == 1);
  // Only the first ops (a depthwise of multiplier 1 among them): older runtimes read it.
  CHECK(stamped_version("se_block_op13", &plain) == kSchemaVersionBase);
  CHECK(plain.egp_op_counts.count("DepthwiseConv2D") == 1);
}

TEST_CASE("emit: header, verified flatbuffer, aligned weights segment") {
  ConvertReport report;
  const std::vector<uint8_t> file = convert_to_bytes(pass_model("tiny_head_op13"), &report);
  FileHeader h;
  REQUIRE(decode_file_header(file.data(), file.size(), &h));
  CHECK(h.header_size == kFileHeaderSize);
  // The merged translation depthwise (multiplier 2) needs the version that added the field.
  CHECK(h.schema_version == kSchemaVersionDepthwiseMultiplier);
  CHECK(h.graph_offset == kFileHeaderSize);
  CHECK(h.weights_offset % kWeightsAlignment == 0);
  CHECK(h.weights_offset >= h.graph_offset + h.graph_size);
  CHECK(h.weights_offset + h.weights_size == file.size());
  flatbuffers::Verifier verifier(file.data() + h.graph_offset, h.graph_size);
  REQUIRE(fb::VerifyModelBuffer(verifier));
  const fb::Model* model = fb::GetModel(file.data() + h.graph_offset);
  CHECK(model->schema_version() == kSchemaVersionDepthwiseMultiplier);
  CHECK(model->producer()->str().find("egopose convert") == 0);
  for (const fb::Buffer* b : *model->buffers()) {
    CHECK(b->offset() % kWeightsAlignment == 0);
    CHECK(b->offset() + b->size() <= h.weights_size);
  }
  CHECK(report.egp_file_bytes == file.size());
  CHECK(report.graph_bytes == h.graph_size);
  CHECK(report.arena_bytes > 0);
}

TEST_CASE("emit: input and outputs keep their ONNX names, order and shapes") {
  ConvertReport report;
  const std::vector<uint8_t> file = convert_to_bytes(pass_model("tiny_head_op9"), &report);
  const fb::Model* model = fb::GetModel(file.data() + kFileHeaderSize);
  const auto* tensors = model->tensors();
  const fb::Tensor* in = tensors->Get(model->inputs()->Get(0));
  CHECK(in->name()->str() == "input");
  CHECK(std::vector<int>(in->shape()->begin(), in->shape()->end()) == std::vector<int>{1, 128, 128, 3});
  CHECK(std::vector<int>(in->onnx_shape()->begin(), in->onnx_shape()->end()) == std::vector<int>{1, 3, 128, 128});
  std::vector<std::string> names;
  for (int t : *model->outputs()) names.push_back(tensors->Get(t)->name()->str());
  CHECK(names == std::vector<std::string>{"feat", "regression", "classification", "translation_raw"});
  const fb::Tensor* reg = tensors->Get(model->outputs()->Get(1));
  CHECK(reg->layout() == fb::Layout::FLAT);
  CHECK(std::vector<int>(reg->shape()->begin(), reg->shape()->end()) == std::vector<int>{1, 2880, 4});
  CHECK(std::vector<int>(reg->onnx_shape()->begin(), reg->onnx_shape()->end()) == std::vector<int>{1, 2880, 4});
  // Two views of regression, at 0 and 16*16*36.
  std::set<int64_t> offsets;
  for (uint32_t t = 0; t < tensors->size(); ++t) {
    if (tensors->Get(t)->view_of() == model->outputs()->Get(1)) offsets.insert(tensors->Get(t)->view_offset());
  }
  CHECK(offsets == std::set<int64_t>{0, 9216});
  // Ops carry ONNX node names and come in topological order (inputs written before use).
  std::set<int> written(model->inputs()->begin(), model->inputs()->end());
  for (const fb::Op* op : *model->ops()) {
    CHECK(op->name()->str().find('/') == 0);
    for (int t : *op->inputs()) CHECK(written.count(t) == 1);
    for (int t : *op->outputs()) {
      written.insert(t);
      if (tensors->Get(t)->view_of() >= 0) written.insert(tensors->Get(t)->view_of());
    }
  }
}

TEST_CASE("emit: weights shared by the levels are stored once") {
  ConvertReport report;
  const std::vector<uint8_t> file = convert_to_bytes(pass_model("tiny_head_op9"), &report);
  const fb::Model* model = fb::GetModel(file.data() + kFileHeaderSize);
  int references = 0;
  std::set<int> distinct;
  for (const fb::Op* op : *model->ops()) {
    if (op->params_type() == fb::OpParams::DepthwiseConv2D) {
      ++references;
      distinct.insert(op->params_as_DepthwiseConv2D()->weights());
    }
  }
  CHECK(references == 6);
  CHECK(distinct.size() == 3);  // box, class and merged translation depthwise, shared by both levels
  CHECK(report.deduplicated_buffers > 0);
  CHECK(report.buffer_count == static_cast<int>(model->buffers()->size()));
}

TEST_CASE("emit: --precision fp16 stores every buffer as halves of the fp32 values, in half the bytes") {
  ConvertReport r32, r16;
  const std::vector<uint8_t> f32 = convert_to_bytes(pass_model("tiny_head_op9"), &r32);
  const std::vector<uint8_t> f16 = convert_to_bytes(pass_model("tiny_head_op9"), &r16, WeightPrecision::kFp16);
  CHECK(r16.precision == WeightPrecision::kFp16);
  FileHeader h32, h16;
  REQUIRE(decode_file_header(f32.data(), f32.size(), &h32));
  REQUIRE(decode_file_header(f16.data(), f16.size(), &h16));
  CHECK(h16.schema_version == kSchemaVersionDepthwiseMultiplier);  // FLOAT16 buffers and the merged translation depthwise
  const fb::Model* m32 = fb::GetModel(f32.data() + h32.graph_offset);
  const fb::Model* m16 = fb::GetModel(f16.data() + h16.graph_offset);
  CHECK(m16->schema_version() == kSchemaVersionDepthwiseMultiplier);
  // The same ops and buffers (deduplication sees the same repeats), each element the rounded half.
  REQUIRE(m16->buffers()->size() == m32->buffers()->size());
  CHECK(r16.deduplicated_buffers == r32.deduplicated_buffers);
  size_t elements = 0, payload16 = 0, payload32 = 0;
  for (uint32_t i = 0; i < m16->buffers()->size(); ++i) {
    const fb::Buffer* b16 = m16->buffers()->Get(i);
    const fb::Buffer* b32 = m32->buffers()->Get(i);
    CHECK(b16->dtype() == fb::DataType::FLOAT16);
    REQUIRE(b16->size() * 2 == b32->size());
    payload16 += b16->size();
    payload32 += b32->size();
    const uint8_t* p16 = f16.data() + h16.weights_offset + b16->offset();
    const uint8_t* p32 = f32.data() + h32.weights_offset + b32->offset();
    for (uint64_t k = 0; k < b16->size() / 2; ++k, ++elements) {
      float v;
      std::memcpy(&v, p32 + 4 * k, 4);
      if (load_half_le(p16 + 2 * k) != float_to_half_bits(v)) {
        FAIL_CHECK("buffer " << i << " element " << k << ": " << v);
        break;
      }
    }
  }
  CHECK(elements > 1000);
  CHECK(payload16 * 2 == payload32);
  CHECK(r16.weights_bytes < r32.weights_bytes * 0.6);
  CHECK(r16.egp_file_bytes < r32.egp_file_bytes);
}

TEST_CASE("emit: the file is written through a .tmp and renamed") {
  const fs::path dir = fs::temp_directory_path() / "egp_converter_emit_test";
  fs::create_directories(dir);
  const fs::path out = dir / "tiny.egp";
  fs::remove(out);
  ConvertOptions options;
  options.input_path = pass_model("conv_swish_op9");
  options.output_path = out.string();
  ConvertReport report;
  REQUIRE(convert_onnx_file(options, &report).ok());
  CHECK(fs::exists(out));
  CHECK(!fs::exists(out.string() + ".tmp"));
  CHECK(fs::file_size(out) == report.egp_file_bytes);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace egp::test

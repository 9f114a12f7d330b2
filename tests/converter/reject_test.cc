// Bad input: unsupported ops and attributes name the node, its op type and its input shapes;
// truncated, non-ONNX, dynamic-shape and wrongly sized models fail with clear errors; nothing is
// ever left at the output path; corrupted files never crash the converter.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <fstream>
#include <iterator>
#include <random>

#include <unistd.h>

#include "apps/egopose/convert_command.h"
#include "converter/converter.h"
#include "converter/emit/egp_writer.h"
#include "converter/onnx/onnx_importer.h"
#include "converter/passes/passes.h"
#include "onnx/onnx_pb.h"
#include "runtime/model.h"
#include "tests/converter/converter_test_util.h"
#include "tests/support/test_random.h"

namespace egp::test {
namespace {

namespace fs = std::filesystem;

fs::path scratch_dir() {
  const fs::path dir = fs::temp_directory_path() / ("egp_converter_reject_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Converts `input` to a fresh output path and checks that it fails and leaves nothing behind.
Status convert_expecting_failure(const std::string& input) {
  const fs::path out = scratch_dir() / "out.egp";
  fs::remove(out);
  ConvertOptions options;
  options.input_path = input;
  options.output_path = out.string();
  ConvertReport report;
  const Status s = convert_onnx_file(options, &report);
  CHECK(!s.ok());
  CHECK(!fs::exists(out));
  CHECK(!fs::exists(out.string() + ".tmp"));
  return s;
}

// Converting pass model `name` fails with `code` and a message holding each of `parts`.
void check_rejected(const std::string& name, StatusCode code, const std::vector<std::string>& parts) {
  CAPTURE(name);
  const Status s = convert_expecting_failure(pass_model(name));
  CHECK(s.code() == code);
  const std::string m = s.message();
  CAPTURE(m);
  for (const std::string& part : parts) {
    CAPTURE(part);
    CHECK(m.find(part) != std::string::npos);
  }
}

TEST_CASE("reject: data movement the runtime cannot do names the node and its op, and writes nothing") {
  check_rejected("concat_constant", StatusCode::kUnsupported, {"(Concat, inputs: ", "data movement of a constant"});
  // An integer activation: the Cast stays ONNX and check_lowered names it.
  check_rejected("cast_to_int", StatusCode::kUnsupported, {"(Cast, inputs: "});
}

TEST_CASE("reject: an unsupported op names the node, its op type and its input shapes") {
  check_rejected("unsupported_op", StatusCode::kUnsupported, {"Elu", "'/Elu'", "[1,8,128,128]"});
}

TEST_CASE("reject: an unsupported attribute names the node, the attribute and the input shapes") {
  check_rejected("unsupported_attribute", StatusCode::kUnsupported,
                 {"dilations=[2,2]", "'/conv/Conv'", "(Conv,", "[1,3,128,128]"});
}

TEST_CASE("reject: dynamic input shape") {
  check_rejected("dynamic_input", StatusCode::kInvalidArgument, {"dynamic shape [1,3,height,width]"});
}

TEST_CASE("reject: input size not a multiple of 128") {
  check_rejected("size_96", StatusCode::kInvalidArgument, {"96x96 is not a multiple of 128"});
}

TEST_CASE("reject: missing, empty, truncated and non-ONNX files") {
  const fs::path dir = scratch_dir();
  CHECK(convert_expecting_failure((dir / "does_not_exist.onnx").string()).code() == StatusCode::kIoError);

  write_bytes(dir / "empty.onnx", "");
  CHECK(convert_expecting_failure((dir / "empty.onnx").string()).code() == StatusCode::kInvalidModel);

  write_bytes(dir / "text.onnx", "this is not an ONNX model, just some text\n");
  Status s = convert_expecting_failure((dir / "text.onnx").string());
  CHECK(s.code() == StatusCode::kInvalidModel);
  CHECK(s.message().find("not an ONNX model") != std::string::npos);

  const std::string model = read_bytes(pass_model("conv_swish_op9"));
  REQUIRE(model.size() > 1000);
  for (size_t keep : {size_t{7}, model.size() / 3, model.size() / 2, model.size() - 40, model.size() - 1}) {
    CAPTURE(keep);
    write_bytes(dir / "truncated.onnx", model.substr(0, keep));
    s = convert_expecting_failure((dir / "truncated.onnx").string());
    CHECK(s.code() == StatusCode::kInvalidModel);
  }

  // An .egp is not an ONNX model either.
  ConvertOptions options;
  options.input_path = pass_model("conv_swish_op9");
  std::vector<uint8_t> egp;
  ConvertReport report;
  REQUIRE(convert_onnx_to_bytes(options, &egp, &report).ok());
  write_bytes(dir / "model.egp.onnx", std::string(egp.begin(), egp.end()));
  CHECK(convert_expecting_failure((dir / "model.egp.onnx").string()).code() == StatusCode::kInvalidModel);
  fs::remove_all(dir);
}

TEST_CASE("reject: an unwritable output path fails without leaving files") {
  ConvertOptions options;
  options.input_path = pass_model("conv_swish_op9");
  options.output_path = (scratch_dir() / "no_such_dir" / "out.egp").string();
  ConvertReport report;
  const Status s = convert_onnx_file(options, &report);
  CHECK(s.code() == StatusCode::kIoError);
  CHECK(!fs::exists(options.output_path));
}

// The export with element 3 of its first float initializer set to `value`; returns that
// initializer's name.
std::string with_bad_weight(const std::string& model_path, float value, const fs::path& out) {
  onnx::ModelProto model;
  REQUIRE(model.ParseFromString(read_bytes(model_path)));
  for (onnx::TensorProto& init : *model.mutable_graph()->mutable_initializer()) {
    if (init.data_type() != onnx::TensorProto_DataType_FLOAT) continue;
    if (init.has_raw_data() && init.raw_data().size() >= 16) {
      std::string raw = init.raw_data();
      std::memcpy(&raw[12], &value, 4);  // little-endian, as ONNX stores it (and this host is)
      init.set_raw_data(raw);
    } else if (init.float_data_size() >= 4) {
      init.set_float_data(3, value);
    } else {
      continue;
    }
    write_bytes(out, model.SerializeAsString());
    return init.name();
  }
  FAIL("no float initializer with 4 elements in " << model_path);
  return "";
}

TEST_CASE("reject: a NaN or Inf weight names the initializer, and nothing is written") {
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    const fs::path edited = scratch_dir() / "bad_weight.onnx";
    const std::string name = with_bad_weight(pass_model("conv_swish_op9"), bad, edited);
    const Status s = convert_expecting_failure(edited.string());
    CAPTURE(s.to_string());
    CHECK(s.code() == StatusCode::kInvalidModel);
    CHECK(s.message().find("initializer '" + name + "': element 3 is " + (std::isnan(bad) ? "NaN" : "+Inf")) !=
          std::string::npos);
  }
}

TEST_CASE("reject: corrupted models never crash the converter") {
  // Random byte flips across the file: each conversion must return (ok or an error), never abort.
  const std::string model = read_bytes(pass_model("fusion_pool_op13"));
  auto rng = make_rng(0xC0FFEE);
  int failures = 0;
  for (int round = 0; round < 300; ++round) {
    std::string bytes = model;
    const int flips = random_int(rng, 1, 8);
    for (int f = 0; f < flips; ++f) {
      bytes[static_cast<size_t>(random_int(rng, 0, static_cast<int>(bytes.size()) - 1))] =
          static_cast<char>(random_int(rng, 0, 255));
    }
    convert::Graph graph;
    convert::ImportInfo info;
    Status s = convert::import_onnx_bytes(bytes, {}, &graph, &info);
    if (s.ok()) s = convert::run_pipeline(graph, convert::default_pipeline());
    std::vector<uint8_t> egp;
    convert::EmitStats stats;
    // Both weight storages: every other round writes fp16.
    const convert::WeightStorage storage = round % 2 ? convert::WeightStorage::kFloat16 : convert::WeightStorage::kFloat32;
    if (s.ok()) s = convert::build_egp_file(graph, "fuzz", storage, &egp, &stats);
    if (s.ok()) {
      // A corrupted model that still converts must give a file the runtime accepts.
      std::unique_ptr<Model> loaded;
      const Status load = Model::load_buffer(egp.data(), egp.size(), &loaded);
      CHECK_MESSAGE(load.ok(), "round " << round << ": converted, then the loader said: " << load.to_string());
    } else {
      CHECK_MESSAGE(!s.message().empty(), "round " << round << ": rejected without a message");
      ++failures;
    }
  }
  MESSAGE(failures << " of 300 corrupted models were rejected");
  CHECK(failures > 0);  // byte flips in a protobuf break most of them
}

TEST_CASE("convert command: exit codes and messages") {
  const fs::path dir = scratch_dir();
  auto run = [](std::vector<std::string> args) {
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    return convert_command_main(static_cast<int>(argv.size()), argv.data());
  };
  CHECK(run({"convert"}) == 2);
  CHECK(run({"convert", "--bogus"}) == 2);
  CHECK(run({"convert", "a.onnx", "b.onnx"}) == 2);
  CHECK(run({"convert", "a.onnx", "-o"}) == 2);
  CHECK(run({"convert", "--help"}) == 0);
  const std::string out = (dir / "cli.egp").string();
  CHECK(run({"convert", pass_model("unsupported_op"), "-o", out}) == 1);
  CHECK(!fs::exists(out));
  CHECK(run({"convert", pass_model("se_block_op9"), "-o", out, "--dump"}) == 0);
  CHECK(fs::exists(out));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace egp::test

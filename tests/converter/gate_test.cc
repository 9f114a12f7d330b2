// One gate: the converter runs the runtime's load checks on the file it is about to write and
// writes nothing when they fail, leaving an existing output untouched. Inputs that are not
// regular files fail with a message naming them.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include <unistd.h>

#include "converter/converter.h"
#include "tests/converter/converter_test_util.h"

namespace egp::test {
namespace {

namespace fs = std::filesystem;

const std::string kPrevious = "an earlier, good conversion\n";

// Converts `model` onto an output that already exists; returns the status after checking that
// the output still holds what it held and that no temporary file is left.
Status convert_onto_existing(const std::string& model) {
  const fs::path dir = fs::temp_directory_path() / ("egp_converter_gate_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path out = dir / "out.egp";
  std::ofstream(out, std::ios::binary) << kPrevious;
  ConvertOptions options;
  options.input_path = model;
  options.output_path = out.string();
  ConvertReport report;
  const Status s = convert_onnx_file(options, &report);
  std::ifstream in(out, std::ios::binary);
  CHECK(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()) == kPrevious);
  CHECK(!fs::exists(out.string() + ".tmp"));
  fs::remove_all(dir);
  return s;
}

TEST_CASE("gate: a Conv with kernel_shape [0,0] is stopped by the load checks and writes nothing") {
  const Status s = convert_onto_existing(pass_model("conv_kernel_zero"));
  CAPTURE(s.to_string());
  CHECK_FALSE(s.ok());
  CHECK(s.message().find("conv_kernel_zero.onnx") != std::string::npos);
  CHECK(s.message().find("kernel 0x0") != std::string::npos);
}

TEST_CASE("gate: a Resize with scales [1,1,0,0] is stopped by the load checks and writes nothing") {
  const Status s = convert_onto_existing(pass_model("resize_scales_zero"));
  CAPTURE(s.to_string());
  CHECK_FALSE(s.ok());
  CHECK(s.message().find("load checks") != std::string::npos);
  CHECK(s.message().find("dimension 0") != std::string::npos);
}

TEST_CASE("gate: a good model still converts onto an existing output") {
  const fs::path dir = fs::temp_directory_path() / ("egp_converter_gate_ok_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path out = dir / "out.egp";
  std::ofstream(out, std::ios::binary) << kPrevious;
  ConvertOptions options;
  options.input_path = pass_model("conv_swish_op13");
  options.output_path = out.string();
  ConvertReport report;
  const Status s = convert_onnx_file(options, &report);
  CHECK_MESSAGE(s.ok(), s.to_string());
  CHECK(fs::file_size(out) == report.egp_file_bytes);
  fs::remove_all(dir);
}

TEST_CASE("gate: a directory as the ONNX input is an error naming it") {
  const fs::path dir = fs::temp_directory_path();
  const Status s = convert_onto_existing(dir.string());
  CHECK(s.code() == StatusCode::kIoError);
  CHECK(s.message().find("'" + dir.string() + "' is a directory") != std::string::npos);
}

}  // namespace
}  // namespace egp::test

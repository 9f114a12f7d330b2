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

struct Conversion {
  Status status;
  std::string output;  // what the output file holds afterwards
  ConvertReport report;
};

// Converts `model` onto an output that already holds kPrevious, checking that no temporary file
// is left.
Conversion convert_onto_existing(const std::string& model) {
  const fs::path dir = fs::temp_directory_path() / ("egp_converter_gate_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path out = dir / "out.egp";
  std::ofstream(out, std::ios::binary) << kPrevious;
  ConvertOptions options;
  options.input_path = model;
  options.output_path = out.string();
  Conversion c;
  c.status = convert_onnx_file(options, &c.report);
  std::ifstream in(out, std::ios::binary);
  c.output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  CHECK(!fs::exists(out.string() + ".tmp"));
  fs::remove_all(dir);
  return c;
}

// Converting pass model `name` fails with a message holding each of `parts`, and the existing
// output keeps what it held.
void check_stopped(const std::string& name, const std::vector<std::string>& parts) {
  const Conversion c = convert_onto_existing(pass_model(name));
  CAPTURE(c.status.to_string());
  CHECK_FALSE(c.status.ok());
  CHECK(c.output == kPrevious);
  for (const std::string& part : parts) {
    CAPTURE(part);
    CHECK(c.status.message().find(part) != std::string::npos);
  }
}

TEST_CASE("gate: a Conv with kernel_shape [0,0] is stopped by the load checks and writes nothing") {
  check_stopped("conv_kernel_zero", {"conv_kernel_zero.onnx", "kernel 0x0"});
}

TEST_CASE("gate: a Resize with scales [1,1,0,0] is stopped by the load checks and writes nothing") {
  check_stopped("resize_scales_zero", {"load checks", "dimension 0"});
}

TEST_CASE("gate: a good model still converts onto an existing output") {
  const Conversion c = convert_onto_existing(pass_model("conv_swish_op13"));
  CHECK_MESSAGE(c.status.ok(), c.status.to_string());
  CHECK(c.output.size() == c.report.egp_file_bytes);
}

TEST_CASE("gate: a directory as the ONNX input is an error naming it") {
  const fs::path dir = fs::temp_directory_path();
  const Conversion c = convert_onto_existing(dir.string());
  CHECK(c.status.code() == StatusCode::kIoError);
  CHECK(c.status.message().find("'" + dir.string() + "' is a directory") != std::string::npos);
  CHECK(c.output == kPrevious);
}

}  // namespace
}  // namespace egp::test

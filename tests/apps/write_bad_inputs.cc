// Writes the bad inputs the CLI error tests feed to egopose: a directory, a FIFO nobody writes,
// .npy files that are all NaN / +Inf / -Inf or whose shape product overflows int64, camera files
// with absurd intrinsics, a model whose only output has no name, and models that lie to the loader
// (an output named "../../escaped_feat5", an onnx_shape larger than its tensor, a NaN weight).
//   egp_write_bad_inputs DIR
#if !defined(_WIN32)
#include <sys/stat.h>
#endif

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "tests/support/egp_builder.h"
#include "tests/support/tiny_graphs.h"
#include "tests/support/write_file.h"

namespace {

// A version-1 .npy of float32 with this shape text (e.g. "(1, 3, 4, 4)") and these values.
bool write_npy(const std::string& path, const std::string& shape, const std::vector<float>& values) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': " + shape + ", }";
  header.append((64 - (10 + header.size() + 1) % 64) % 64, ' ');
  header.push_back('\n');
  std::string bytes = "\x93NUMPY";
  bytes += '\x01';
  bytes += '\x00';
  bytes += static_cast<char>(header.size() & 0xff);
  bytes += static_cast<char>(header.size() >> 8);
  bytes += header;
  bytes.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
  return egp::test::write_file(path, bytes.data(), bytes.size());
}

// input [1,4,4,3] -> 1x1 conv (3->3) -> output, with one thing about the output or its weights wrong.
std::vector<uint8_t> lying_model(const std::string& output_name, std::vector<int32_t> onnx_shape, float weight) {
  egp::test::EgpBuilder b;
  const int in = b.add_tensor("input", {1, 4, 4, 3}, {1, 3, 4, 4});
  const int out = b.add_tensor(output_name, {1, 4, 4, 3}, onnx_shape);
  const int w = b.add_buffer({1, 0, 0, 0, 1, 0, 0, 0, weight});
  b.add_op(egp::fb::OpParams::Conv2D, egp::fb::CreateConv2D(b.fbb(), 1, 1, 1, 1, 0, 0, 0, 0, 1, w).Union(), {in}, {out}, "conv");
  return b.finish({in}, {out});
}

bool write_bad_inputs(const std::string& dir) {
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  std::filesystem::create_directories(dir + "/a_directory", ec);
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> n(48, std::numeric_limits<float>::quiet_NaN()), p(48, inf), m(48, -inf);
  const std::vector<uint8_t> model = egp::test::unnamed_output_graph(8, 3);
  const std::vector<uint8_t> escaped = lying_model("../../escaped_feat5", {1, 3, 4, 4}, 1);
  const std::vector<uint8_t> overrun = lying_model("feat5", {1, 64, 17, 16}, 1);
  const std::vector<uint8_t> nan_weight = lying_model("feat5", {1, 3, 4, 4}, std::numeric_limits<float>::quiet_NaN());
  const std::vector<float> ones(48, 1.0f);
#if defined(_WIN32)
  const bool fifo_ok = true;  // Windows has no FIFOs: the FIFO CLI test is POSIX-only
#else
  const bool fifo_ok = ::mkfifo((dir + "/model.fifo").c_str(), 0600) == 0;
#endif
  const bool ok = !ec && fifo_ok &&
                  write_npy(dir + "/all_nan.npy", "(1, 3, 4, 4)", n) && write_npy(dir + "/all_inf.npy", "(1, 3, 4, 4)", p) &&
                  write_npy(dir + "/all_neg_inf.npy", "(1, 3, 4, 4)", m) &&
                  write_npy(dir + "/shape_overflow.npy", "(4294967296, 4294967296, 4)", {}) &&
                  egp::test::write_text_file(dir + "/camera_huge_fx.txt", "1e308 688.9 435.9 242.5\n") &&
                  egp::test::write_text_file(dir + "/camera_huge_cx.txt", "687.7 688.9 1e300 242.5\n") &&
                  egp::test::write_file(dir + "/unnamed_output.egp", model) &&
                  egp::test::write_file(dir + "/escaped_output.egp", escaped) &&
                  egp::test::write_file(dir + "/onnx_shape_overrun.egp", overrun) &&
                  egp::test::write_file(dir + "/nan_weight.egp", nan_weight) &&
                  write_npy(dir + "/ones.npy", "(1, 3, 4, 4)", ones);
  if (ok) std::printf("wrote the bad inputs into %s\n", dir.c_str());
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  return egp::test::generator_main(argc, argv, "egp_write_bad_inputs", write_bad_inputs);
}

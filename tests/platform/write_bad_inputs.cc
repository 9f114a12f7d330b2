// Writes the bad inputs the CLI error tests feed to egopose: a directory, a FIFO nobody writes,
// .npy files that are all NaN / +Inf / -Inf or whose shape product overflows int64, camera files
// with absurd intrinsics, and a model whose only output has no name.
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

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: egp_write_bad_inputs DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  std::filesystem::create_directories(dir + "/a_directory", ec);
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> n(48, std::numeric_limits<float>::quiet_NaN()), p(48, inf), m(48, -inf);
  const std::vector<uint8_t> model = egp::test::unnamed_output_graph(8, 3);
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
                  egp::test::write_file(dir + "/unnamed_output.egp", model.data(), model.size());
  if (!ok) {
    std::fprintf(stderr, "egp_write_bad_inputs: cannot write into %s\n", dir.c_str());
    return 1;
  }
  std::printf("wrote the bad inputs into %s\n", dir.c_str());
  return 0;
}

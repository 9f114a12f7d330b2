// Writes the inputs the C API test and the CLI tests read: the in-memory pose test network as a
// .egp file, a deterministic 896x504 NV12 frame, and camera files (good and bad).
//   egp_write_test_inputs DIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/platform/pose_test_graph.h"
#include "tests/support/write_file.h"

using egp::test::write_file;
using egp::test::write_text_file;

namespace {

bool write_test_inputs(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  egp::test::PoseGraphOptions g;
  g.score_bias = 0.5f;
  const std::vector<uint8_t> model = egp::test::pose_test_graph(g);
  egp::test::PoseGraphOptions short_head;
  short_head.short_head = true;
  const std::vector<uint8_t> bad_model = egp::test::pose_test_graph(short_head);
  // NV12 896x504: a smooth gradient with a bright square, chroma varying slowly.
  const int w = 896, h = 504;
  std::vector<uint8_t> frame(static_cast<size_t>(w) * h * 3 / 2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool square = x > 500 && x < 620 && y > 150 && y < 270;
      frame[static_cast<size_t>(y) * w + x] = static_cast<uint8_t>(square ? 220 : 40 + (x + y) % 160);
    }
  for (int y = 0; y < h / 2; ++y)
    for (int x = 0; x < w / 2; ++x) {
      frame[static_cast<size_t>(w) * h + static_cast<size_t>(y) * w + 2 * x] = static_cast<uint8_t>(100 + x % 56);
      frame[static_cast<size_t>(w) * h + static_cast<size_t>(y) * w + 2 * x + 1] = static_cast<uint8_t>(150 - y % 40);
    }
  return write_file(dir + "/pose_test_graph.egp", model) &&
         write_file(dir + "/pose_test_graph_short_head.egp", bad_model) &&
         write_file(dir + "/frame_896x504.nv12", frame) &&
         write_text_file(dir + "/camera_params_hololens2.txt",
                         "687.7084133264314 688.8967461985196 435.87585657815976 242.48218786961218 1000 1.0\n") &&
         write_text_file(dir + "/camera_params_missing.txt", "687.7 688.9 435.9\n") &&
         write_text_file(dir + "/camera_params_nan.txt", "687.7 nan 435.9 242.5 1000 1\n");
}

}  // namespace

int main(int argc, char** argv) {
  return egp::test::generator_main(argc, argv, "egp_write_test_inputs", write_test_inputs);
}

// A tiny stand-in for the pose network, built in memory with EgpBuilder: same input and the same
// five heads (names, (1,N,K) shapes, anchor layout, sigmoid scores) as the real export, so the
// engines, the C API and the CLI can be tested without the converter or the 16 MB model.
//   input [1,S,S,3] -> 8x8/8 conv (8 channels) = P3 -> 2x2/2 max-pools = P4..P7
//   -> per head and level a 1x1 conv to 9·K channels, written into its slice of the head output.
// S must be 128 (the pools halve 16 -> 1 exactly).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace egp::test {

struct PoseGraphOptions {
  int input_size = 128;
  std::string drop_output;   // leave this head out (a model post-processing cannot use)
  bool short_head = false;   // the regression head misses its P7 level: wrong N
  bool non_square = false;   // input [1,S,2S,3]
  float score_bias = 0.0f;   // added before the sigmoid: > 0 makes more anchors pass 0.5
  float depth_bias = 0.0f;   // added to every raw depth: 1e36 makes a pose that is inf in float32
};

std::vector<uint8_t> pose_test_graph(const PoseGraphOptions& options = PoseGraphOptions());

}  // namespace egp::test

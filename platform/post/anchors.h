// The EfficientPose anchors the network's heads are relative to (docs/network.md, "Anchors"),
// generated here instead of read from anchors_256.txt.
//
// Levels P3..P7 (strides 8..128), feature map side (S + 2^L - 1) / 2^L, base size 4·stride,
// ratios (h/w) {1, 0.5, 2}, scales {2^0, 2^(1/3), 2^(2/3)} rounded to float32. Order: level,
// then row, then column, then the 9 anchors of the cell, scale first:
//   a = scale_index·3 + ratio_index
// (EfficientPose repeats the scales and tiles the ratios; the network was trained on that order).
// Width and height: w = sqrt(base²·scale² / ratio), h = w·ratio, centred on ((col+0.5)·stride,
// (row+0.5)·stride); computed in double and stored as float32.
// Translation anchors are (cx, cy, stride), shared by the 9 anchors of a cell.
#pragma once

#include <cstddef>
#include <vector>

#include "base/status.h"

namespace egp {

constexpr int kAnchorLevels = 5;  // P3..P7
constexpr int kAnchorsPerCell = 9;

struct AnchorSet {
  int input_size = 0;
  size_t count = 0;
  std::vector<float> boxes;        // count x 4: x1, y1, x2, y2 (network input pixels)
  std::vector<float> translation;  // count x 3: cx, cy, stride
  size_t level_offset[kAnchorLevels] = {};  // first flat index of P3..P7
  int level_side[kAnchorLevels] = {};
};

// Anchor count for a square S x S input (12,276 at 256, 49,104 at 512).
size_t anchor_count(int input_size);
Status make_anchors(int input_size, AnchorSet* out);

}  // namespace egp

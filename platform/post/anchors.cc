#include "platform/post/anchors.h"

#include <cmath>

namespace egp {
namespace {

constexpr double kRatios[3] = {1.0, 0.5, 2.0};

int level_side(int input_size, int level) { return (input_size + (1 << level) - 1) >> level; }

}  // namespace

size_t anchor_count(int input_size) {
  if (input_size < 1) return 0;
  size_t n = 0;
  for (int level = 3; level <= 7; ++level) {
    const size_t side = static_cast<size_t>(level_side(input_size, level));
    n += side * side * kAnchorsPerCell;
  }
  return n;
}

Status make_anchors(int input_size, AnchorSet* out) {
  if (!out) return invalid_argument("make_anchors: output is null");
  if (input_size < 1 || input_size > 4096)
    return invalid_argument("anchors: input size " + std::to_string(input_size) + " is out of range 1..4096");
  // Scales are float32 in the original (np.array(..., dtype=float32)); the rest is double.
  const double scales[3] = {static_cast<double>(1.0f), static_cast<double>(static_cast<float>(std::pow(2.0, 1.0 / 3.0))),
                            static_cast<double>(static_cast<float>(std::pow(2.0, 2.0 / 3.0)))};
  AnchorSet a;
  a.input_size = input_size;
  a.count = anchor_count(input_size);
  a.boxes.resize(a.count * 4);
  a.translation.resize(a.count * 3);
  size_t idx = 0;
  for (int level = 3; level <= 7; ++level) {
    const int side = level_side(input_size, level);
    const double stride = static_cast<double>(1 << level);
    const double base = 4.0 * stride;
    double half_w[kAnchorsPerCell], half_h[kAnchorsPerCell];
    for (int k = 0; k < kAnchorsPerCell; ++k) {
      const double side_len = base * scales[k / 3];
      const double ratio = kRatios[k % 3];
      const double w = std::sqrt(side_len * side_len / ratio);
      half_w[k] = 0.5 * w;
      half_h[k] = 0.5 * (w * ratio);
    }
    a.level_offset[level - 3] = idx;
    a.level_side[level - 3] = side;
    for (int row = 0; row < side; ++row) {
      for (int col = 0; col < side; ++col) {
        const double cx = (col + 0.5) * stride, cy = (row + 0.5) * stride;
        for (int k = 0; k < kAnchorsPerCell; ++k, ++idx) {
          float* b = &a.boxes[idx * 4];
          b[0] = static_cast<float>(cx - half_w[k]);
          b[1] = static_cast<float>(cy - half_h[k]);
          b[2] = static_cast<float>(cx + half_w[k]);
          b[3] = static_cast<float>(cy + half_h[k]);
          float* t = &a.translation[idx * 3];
          t[0] = static_cast<float>(cx);
          t[1] = static_cast<float>(cy);
          t[2] = static_cast<float>(stride);
        }
      }
    }
  }
  *out = std::move(a);
  return Status();
}

}  // namespace egp

// Test frames: random pixels in any format, with row padding filled with a marker value so that a
// read outside the row shows up as a mismatch, and owned storage per plane.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "platform/pre/frame.h"

namespace egp::test {

struct OwnedFrame {
  std::vector<uint8_t> plane[3];
  Frame frame;
};

// pad[p] extra bytes per row of plane p (0 = tightly packed).
inline OwnedFrame random_frame(std::mt19937_64& rng, PixelFormat format, int width, int height, const int pad[3]) {
  OwnedFrame o;
  o.frame.format = format;
  o.frame.width = width;
  o.frame.height = height;
  std::uniform_int_distribution<int> byte(0, 255);
  for (int p = 0; p < plane_count(format); ++p) {
    const size_t row = plane_row_bytes(format, width, p);
    const int rows = plane_rows(format, height, p);
    const size_t stride = row + static_cast<size_t>(pad[p]);
    o.plane[p].assign(stride * static_cast<size_t>(rows), 0xA5);
    for (int y = 0; y < rows; ++y)
      for (size_t x = 0; x < row; ++x) o.plane[p][stride * static_cast<size_t>(y) + x] = static_cast<uint8_t>(byte(rng));
    o.frame.planes[p] = o.plane[p].data();
    o.frame.strides[p] = static_cast<int>(stride);
    o.frame.plane_bytes[p] = o.plane[p].size();
  }
  return o;
}

}  // namespace egp::test

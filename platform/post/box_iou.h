// Intersection over union of two x1 y1 x2 y2 boxes, 0 when their union is empty: the decoder's
// NMS, and the demo's test of whether a detection is on the drill (tools/syndrill/metrics.py's
// rule), in float or double pixels.
#pragma once

#include <algorithm>

namespace egp {

template <class A, class B>
inline double box_iou(const A* a, const B* b) {
  const double iw = std::max(0.0, std::min<double>(a[2], b[2]) - std::max<double>(a[0], b[0]));
  const double ih = std::max(0.0, std::min<double>(a[3], b[3]) - std::max<double>(a[1], b[1]));
  const double inter = iw * ih;
  const double area_a = (double(a[2]) - a[0]) * (double(a[3]) - a[1]);
  const double area_b = (double(b[2]) - b[0]) * (double(b[3]) - b[1]);
  const double uni = area_a + area_b - inter;
  return uni > 0 ? inter / uni : 0.0;
}

}  // namespace egp

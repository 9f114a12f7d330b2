// The median latency and error figures bench and demo print.
#pragma once

#include <algorithm>
#include <vector>

namespace egp::cli {

// The middle value, or the mean of the middle two for an even count. An empty sample gives
// `if_empty`: 0 in the timing summaries, NaN where an error has no detection to be taken over.
inline double median(std::vector<double> v, double if_empty = 0) {
  if (v.empty()) return if_empty;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace egp::cli

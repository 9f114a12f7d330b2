// One session over a test graph: load it, run it at a fixed thread count and precision, and keep
// output 0 with the counts that say where it ran. Fails the calling test case on any error.
#pragma once

#include <cstdint>
#include <vector>

#include "runtime/precision.h"

namespace egp::test {

struct SessionRun {
  std::vector<float> output;  // output 0 after the last frame
  int threads = 0;            // the session's thread count (a one-core machine caps the request)
  double regions = 0;         // parallel regions per frame
};

SessionRun run_fixed_threads(const std::vector<uint8_t>& file, int threads, Precision precision,
                             const std::vector<float>& input, int frames = 1);

}  // namespace egp::test

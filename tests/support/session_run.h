// One session over a test graph: load it, run it at a fixed thread count and precision, and keep
// its outputs with the counts that say where it ran. Fails the calling test case on any error.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/precision.h"

namespace egp::test {

struct SessionRun {
  std::vector<float> output;                // output 0 after the last frame
  std::vector<std::vector<float>> outputs;  // every output after the last frame
  std::vector<std::string> names;           // their names
  int threads = 0;                          // the session's thread count (a one-core machine caps the request)
  double regions = 0;                       // parallel regions per frame
  size_t chains = 0, chained_ops = 0;       // chains side by side (op_schedule.h)
};

SessionRun run_fixed_threads(const std::vector<uint8_t>& file, int threads, Precision precision,
                             const std::vector<float>& input, int frames = 1);

}  // namespace egp::test

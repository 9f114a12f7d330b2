// Emission: the optimized IR (all egp ops, NHWC) -> the .egp file bytes (file_header.h layout:
// header, flatbuffer, 64-byte aligned weights segment), and the atomic file write.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/status.h"
#include "converter/ir/graph.h"

namespace egp::convert {

struct EmitStats {
  uint64_t graph_bytes = 0;
  uint64_t weights_bytes = 0;
  int tensor_count = 0;
  int buffer_count = 0;        // after deduplication
  int deduplicated_buffers = 0;  // weight references that reused an identical buffer
};

// How weight and bias buffers are stored: float32, or IEEE half (half the file; the runtime
// widens them or computes in fp16, see SessionOptions::precision).
enum class WeightStorage { kFloat32, kFloat16 };

// Fails, naming the node, if any op has no egp form, when a weight does not fit the storage
// (|w| > 65504 in fp16), and when the runtime's loader (Model::load) would reject the file: what
// this returns always loads.
Status build_egp_file(const Graph& graph, const std::string& producer, WeightStorage storage, std::vector<uint8_t>* file,
                      EmitStats* stats);

}  // namespace egp::convert

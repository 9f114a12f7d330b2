// ONNX front end: reads a .onnx file (libonnx protobuf) into the converter IR, with static shapes
// inferred and constant subgraphs evaluated (but not yet removed; that is fold_constants' job).
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "base/status.h"
#include "converter/ir/graph.h"

namespace egp::convert {

struct ImportOptions {
  // The network's P7 stride: BiFPN up/down-sampling only lines up for multiples of it.
  int64_t input_size_multiple = 128;
};

struct ImportInfo {
  int64_t opset = 0;
  std::string producer;                 // "pytorch 1.13.0"
  std::map<std::string, int> op_counts;  // ONNX node types as found in the file
  int node_count = 0;
};

Status import_onnx_file(const std::string& path, const ImportOptions& options, Graph* graph, ImportInfo* info);

// Same, from the file's bytes (tests feed corrupted buffers through this).
Status import_onnx_bytes(const std::string& bytes, const ImportOptions& options, Graph* graph, ImportInfo* info);

}  // namespace egp::convert

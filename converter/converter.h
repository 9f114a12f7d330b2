// Library API of the ONNX -> .egp converter (`egopose convert` is a thin CLI over it).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "base/status.h"

namespace egp {

enum class WeightPrecision { kFp32, kFp16 };

// "fp32" / "fp16" (the --precision values).
const char* weight_precision_name(WeightPrecision p);
bool parse_weight_precision(const std::string& name, WeightPrecision* out);

struct ConvertOptions {
  std::string input_path;   // MODEL.onnx
  std::string output_path;  // MODEL.egp; written via MODEL.egp.tmp + rename
  bool dump = false;        // fill ConvertReport::dump with the optimized graph
  // Input H and W must be multiples of this (the network's P7 stride).
  int64_t input_size_multiple = 128;
  // kFp16 stores weights and biases as IEEE half: half the file, and what the runtime computes
  // fp16 from where the CPU has FP16 arithmetic (it widens them to fp32 elsewhere).
  WeightPrecision precision = WeightPrecision::kFp32;
};

struct ConvertReport {
  int64_t opset = 0;
  std::string producer;                       // of the ONNX file
  std::vector<int64_t> input_shape;           // ONNX NCHW
  std::map<std::string, int> onnx_op_counts;  // before: ONNX node types
  int onnx_node_count = 0;
  std::map<std::string, int> egp_op_counts;   // after: egp op types
  int egp_op_count = 0;
  int tensor_count = 0;
  int buffer_count = 0;
  int deduplicated_buffers = 0;
  uint64_t onnx_file_bytes = 0;
  uint64_t egp_file_bytes = 0;
  uint64_t graph_bytes = 0;
  uint64_t weights_bytes = 0;
  WeightPrecision precision = WeightPrecision::kFp32;  // of the weights as written
  uint64_t arena_bytes = 0;  // runtime/arena_plan.h's plan for the converted graph
  double seconds = 0.0;
  std::string dump;
};

// Converts options.input_path into options.output_path. On failure nothing is left at the
// output path (and no .tmp either).
Status convert_onnx_file(const ConvertOptions& options, ConvertReport* report);

// The same conversion into memory, for tests; output_path is ignored.
Status convert_onnx_to_bytes(const ConvertOptions& options, std::vector<uint8_t>* egp_file, ConvertReport* report);

}  // namespace egp

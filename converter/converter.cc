#include "converter/converter.h"

#include <chrono>
#include <cstdio>
#include <sys/stat.h>

#include "base/write_file.h"
#include "converter/emit/egp_writer.h"
#include "converter/ir/dump.h"
#include "converter/onnx/onnx_importer.h"
#include "converter/passes/passes.h"
#include "runtime/arena_plan.h"
#include "runtime/format/egp_generated.h"
#include "runtime/format/file_header.h"

namespace egp {

namespace {
constexpr const char* kProducer = "egopose convert 0.1.0";
}

const char* weight_precision_name(WeightPrecision p) { return p == WeightPrecision::kFp16 ? "fp16" : "fp32"; }

bool parse_weight_precision(const std::string& name, WeightPrecision* out) {
  if (name == "fp32") {
    *out = WeightPrecision::kFp32;
  } else if (name == "fp16") {
    *out = WeightPrecision::kFp16;
  } else {
    return false;
  }
  return true;
}

Status convert_onnx_to_bytes(const ConvertOptions& options, std::vector<uint8_t>* egp_file, ConvertReport* report) {
  const auto start = std::chrono::steady_clock::now();
  *report = ConvertReport();
  struct stat st;
  if (::stat(options.input_path.c_str(), &st) == 0) report->onnx_file_bytes = static_cast<uint64_t>(st.st_size);

  convert::Graph graph;
  convert::ImportInfo info;
  convert::ImportOptions import_options;
  import_options.input_size_multiple = options.input_size_multiple;
  EGP_RETURN_IF_ERROR(convert::import_onnx_file(options.input_path, import_options, &graph, &info));
  report->opset = info.opset;
  report->producer = info.producer;
  report->onnx_op_counts = info.op_counts;
  report->onnx_node_count = info.node_count;
  report->input_shape = graph.value(graph.inputs[0]).shape;

  EGP_RETURN_IF_ERROR(convert::run_pipeline(graph, convert::default_pipeline()));
  if (options.dump) report->dump = convert::dump_graph(graph);

  convert::EmitStats stats;
  const convert::WeightStorage storage =
      options.precision == WeightPrecision::kFp16 ? convert::WeightStorage::kFloat16 : convert::WeightStorage::kFloat32;
  const Status emitted = convert::build_egp_file(graph, kProducer, storage, egp_file, &stats);
  if (!emitted.ok()) return Status(emitted.code(), options.input_path + ": " + emitted.message());
  report->egp_op_counts = convert::count_ops(graph);
  for (const auto& c : report->egp_op_counts) report->egp_op_count += c.second;
  report->tensor_count = stats.tensor_count;
  report->buffer_count = stats.buffer_count;
  report->deduplicated_buffers = stats.deduplicated_buffers;
  report->graph_bytes = stats.graph_bytes;
  report->weights_bytes = stats.weights_bytes;
  report->precision = options.precision;
  report->egp_file_bytes = egp_file->size();

  // The runtime's own plan (all outputs requested), so the figure matches what Session needs.
  const fb::Model* model = fb::GetModel(egp_file->data() + kFileHeaderSize);
  report->arena_bytes = plan_arena(*model, {}).arena_bytes;

  report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Status::ok_status();
}

Status convert_onnx_file(const ConvertOptions& options, ConvertReport* report) {
  if (options.output_path.empty()) return invalid_argument("no output path");
  const auto start = std::chrono::steady_clock::now();
  std::vector<uint8_t> bytes;
  EGP_RETURN_IF_ERROR(convert_onnx_to_bytes(options, &bytes, report));
  EGP_RETURN_IF_ERROR(write_file_atomically(options.output_path, bytes.data(), bytes.size()));
  report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Status::ok_status();
}

}  // namespace egp

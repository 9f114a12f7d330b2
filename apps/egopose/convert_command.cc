#include "apps/egopose/convert_command.h"

#include <cstdio>
#include <string>

#include "apps/egopose/cli_args.h"
#include "converter/converter.h"
#include "converter/ir/dump.h"

namespace egp {
namespace {

const cli::CommandSpec kConvertSpec = {
    "convert", "egopose convert MODEL.onnx [-o MODEL.egp] [--precision fp32|fp16] [--dump]",
    "Converts an ONNX export of the HMD-EgoPose network (opset 9..17) into the .egp graph the runtime\n"
    "loads. The file is checked by the runtime's loader before it is written; on any error nothing is\n"
    "written and an existing output is left as it was.\n\n"
    "  -o, --output PATH  output file (default: MODEL with .egp instead of .onnx)\n"
    "  --precision P      how weights and biases are stored: fp32 (default) or fp16 (IEEE half:\n"
    "                     half the file; the runtime computes in fp16 where the CPU has FP16\n"
    "                     arithmetic and widens them to fp32 elsewhere; a weight beyond 65504 fails)\n"
    "  --dump             print the optimized graph: op counts and one line per op\n\n"
    "Exit codes: 0 ok, 1 error (the message names the node, file or value), 2 wrong command line.\n",
    {"output", "precision"},
    {"dump"}};

std::string with_thousands(uint64_t v) {
  std::string digits = std::to_string(v), out;
  for (size_t i = 0; i < digits.size(); ++i) {
    if (i && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::string default_output(const std::string& input) {
  const std::string ext = ".onnx";
  if (input.size() > ext.size() && input.compare(input.size() - ext.size(), ext.size(), ext) == 0) {
    return input.substr(0, input.size() - ext.size()) + ".egp";
  }
  return input + ".egp";
}

void print_report(const ConvertOptions& options, const ConvertReport& r) {
  std::string shape;
  for (size_t i = 0; i < r.input_shape.size(); ++i) shape += (i ? "," : "") + std::to_string(r.input_shape[i]);
  std::printf("egopose convert: %s -> %s\n", options.input_path.c_str(), options.output_path.c_str());
  std::printf("  source:  opset %lld, %s, input [%s]\n", static_cast<long long>(r.opset), r.producer.c_str(), shape.c_str());
  std::printf("  before:  %d ONNX nodes: %s\n", r.onnx_node_count, convert::format_op_counts(r.onnx_op_counts).c_str());
  std::printf("  after:   %d egp ops: %s\n", r.egp_op_count, convert::format_op_counts(r.egp_op_counts).c_str());
  std::printf("  size:    .egp %s bytes (graph %s, %s weights %s in %d buffers, %d references shared) vs .onnx %s bytes\n",
              with_thousands(r.egp_file_bytes).c_str(), with_thousands(r.graph_bytes).c_str(),
              weight_precision_name(r.precision), with_thousands(r.weights_bytes).c_str(), r.buffer_count, r.deduplicated_buffers,
              with_thousands(r.onnx_file_bytes).c_str());
  std::printf("  arena:   %s bytes (runtime plan_arena, all outputs)\n", with_thousands(r.arena_bytes).c_str());
  std::printf("  time:    %.3f s\n", r.seconds);
}

}  // namespace

int convert_command_main(int argc, char** argv) {
  cli::Args args;
  if (const int code = cli::parse_command_line(kConvertSpec, argc - 1, argv + 1, &args); code >= 0) return code;
  if (args.positional().size() != 1)
    return cli::usage_error(kConvertSpec, args.positional().empty() ? "no model given" : "more than one model given");
  ConvertOptions options;
  options.input_path = args.positional()[0];
  options.output_path = args.get("output");
  options.dump = args.has("dump");
  if (args.has("precision") && !parse_weight_precision(args.get("precision"), &options.precision))
    return cli::usage_error(kConvertSpec, "--precision must be fp32 or fp16, got '" + args.get("precision") + "'");
  if (options.output_path.empty()) options.output_path = default_output(options.input_path);

  ConvertReport report;
  const Status status = convert_onnx_file(options, &report);
  if (!status.ok()) {
    std::fprintf(stderr, "egopose convert: error: %s\n", status.to_string().c_str());
    return 1;
  }
  if (options.dump) std::fputs(report.dump.c_str(), stdout);
  print_report(options, report);
  return 0;
}

}  // namespace egp

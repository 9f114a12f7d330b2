#include "converter/convert_command.h"

#include <cstdio>
#include <string>

#include "converter/converter.h"
#include "converter/ir/dump.h"

namespace egp {
namespace {

constexpr const char* kUsage =
    "usage: egopose convert MODEL.onnx [-o MODEL.egp] [--dump]\n"
    "  Converts an ONNX export of the HMD-EgoPose network (opset 9..17) into the .egp graph.\n"
    "  -o PATH   output file (default: MODEL with .egp instead of .onnx)\n"
    "  --dump    print the optimized graph: op counts and one line per op\n";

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
  std::printf("  size:    .egp %s bytes (graph %s, weights %s in %d buffers, %d references shared) vs .onnx %s bytes\n",
              with_thousands(r.egp_file_bytes).c_str(), with_thousands(r.graph_bytes).c_str(),
              with_thousands(r.weights_bytes).c_str(), r.buffer_count, r.deduplicated_buffers,
              with_thousands(r.onnx_file_bytes).c_str());
  std::printf("  arena:   %s bytes (runtime plan_arena, all outputs)\n", with_thousands(r.arena_bytes).c_str());
  std::printf("  time:    %.3f s\n", r.seconds);
}

}  // namespace

int convert_command_main(int argc, char** argv) {
  ConvertOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (arg == "-o" || arg == "--output") {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "egopose convert: %s needs a path\n%s", arg.c_str(), kUsage);
        return 2;
      }
      options.output_path = argv[++i];
    } else if (arg == "--dump") {
      options.dump = true;
    } else if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr, "egopose convert: unknown option '%s'\n%s", arg.c_str(), kUsage);
      return 2;
    } else if (options.input_path.empty()) {
      options.input_path = arg;
    } else {
      std::fprintf(stderr, "egopose convert: more than one model given ('%s')\n%s", arg.c_str(), kUsage);
      return 2;
    }
  }
  if (options.input_path.empty()) {
    std::fprintf(stderr, "egopose convert: no model given\n%s", kUsage);
    return 2;
  }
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

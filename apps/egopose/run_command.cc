// egopose run MODEL.egp --input X.npy --output-dir D [--threads N]
// The input must be finite: NaN or Inf anywhere in it is an error (exit 1), not propagated.
#include <cstdio>
#include <filesystem>
#include <set>
#include <vector>

#include "apps/egopose/cli_args.h"
#include "apps/egopose/commands.h"
#include "apps/egopose/network_input.h"
#include "apps/egopose/npy_file.h"
#include "apps/egopose/tensor_layout.h"
#include "runtime/output_name.h"
#include "runtime/session.h"

namespace egp::cli {
namespace {

// Writes an output in its ONNX shape: NHWC activations go back to NCHW.
Status save_output(const std::string& dir, const TensorView& v) {
  const std::string path = dir + "/" + v.name + ".npy";
  if (v.shape.size() == 4 && v.onnx_shape.size() == 4 && v.onnx_shape[1] == v.shape[3] && v.shape[3] != 1) {
    std::vector<float> nchw(v.elements);
    nhwc_to_nchw(v.data, static_cast<size_t>(v.shape[1]), static_cast<size_t>(v.shape[2]), static_cast<size_t>(v.shape[3]), nchw.data());
    return write_npy(path, v.onnx_shape, nchw.data());
  }
  return write_npy(path, v.onnx_shape, v.data);
}

// The loader already holds output names to this; checked again here because the names become
// paths: whatever a model says, nothing is written outside D and no output overwrites another.
Status check_output_file_names(const Session& session) {
  std::set<std::string> seen;
  for (size_t i = 0; i < session.output_count(); ++i) {
    const std::string& name = session.output(i).name;
    const std::string why = why_not_output_name(name);
    if (!why.empty()) return invalid_model("output " + std::to_string(i) + " cannot be written as a file: " + why);
    if (!seen.insert(name).second) return invalid_model("two outputs are named '" + name + "': one would overwrite the other");
  }
  return Status();
}

}  // namespace

int report_failure(const char* command, const char* message) {
  std::fprintf(stderr, "egopose %s: %s\n", command, message);
  return 1;
}

const CommandSpec kRunSpec = {
    "run", "egopose run MODEL.egp --input X.npy --output-dir D [--threads N] [--precision P]",
    "Runs the network once on a tensor and writes every output as D/<name>.npy, in its ONNX shape\n"
    "and layout (NCHW for image-like outputs), float32.\n\n"
    "  --input X.npy      the network input: NCHW (1,3,S,S) as exported, or NHWC (1,S,S,3); ImageNet-\n"
    "                     normalised RGB. It must be finite: NaN or Inf is an error (exit 1).\n"
    "  --output-dir D     created if missing\n"
    "  --threads N        0 (default): one per available core; more than the cores are capped\n"
    "  --precision P      auto (default): fp16 arithmetic where the CPU has it and the model stores\n"
    "                     fp16 weights (convert --precision fp16), else fp32; fp32; or fp16 (fails on\n"
    "                     a CPU without FP16 arithmetic). Inputs and outputs are float32 always.\n\n"
    "Outputs of the HMD-EgoPose network at S = 256 (N = 12276 anchors; 49104 at 512):\n"
    "  feat1..feat5       (1,64,S/8,S/8) .. (1,64,S/128,S/128)  BiFPN features P3..P7\n"
    "  regression         (1,N,4)   box deltas (ty, tx, th, tw) against the anchor\n"
    "  classification     (1,N,1)   drill score, after the sigmoid\n"
    "  rotation           (1,N,3)   axis-angle vector / pi (multiply by pi for radians)\n"
    "  translation_raw    (1,N,3)   (dx, dy) in units of the level's stride, depth in metres\n"
    "  hand               (1,N,63)  21 joints x (x, y, z), camera frame, metres\n"
    "Anchor n = level offset + (row * W + col) * 9 + a, levels P3..P7 (docs/network.md).\n\n"
    "Exit codes: 0 ok, 1 error (the message names the file or value), 2 wrong command line.\n",
    {"input", "output-dir", "threads", "precision"},
    {}};

int run_command(int argc, char** argv) {
  Args args;
  if (const int code = parse_command_line(kRunSpec, argc, argv, &args); code >= 0) return code;
  int threads = 0;
  Precision precision = Precision::kAuto;
  Status st = args.get_int("threads", 0, 0, kMaxSessionThreads, &threads);
  if (st.ok()) st = precision_option(args, &precision);
  if (!st.ok()) return usage_error(kRunSpec, st.message());
  if (args.positional().size() != 1 || !args.has("input") || !args.has("output-dir"))
    return usage_error(kRunSpec, "needs one MODEL.egp, --input and --output-dir");
  std::unique_ptr<Model> model;
  std::unique_ptr<Session> session;
  st = Model::load_file(args.positional()[0], &model);
  SessionOptions options;
  options.threads = threads;
  options.precision = precision;
  if (st.ok()) st = Session::create(*model, options, &session);
  if (st.ok()) st = load_input(args.get("input"), session->input());
  if (st.ok()) st = session->run();
  if (st.ok()) st = check_output_file_names(*session);
  const std::string dir = args.get("output-dir");
  if (st.ok()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) st = io_error("cannot create '" + dir + "': " + ec.message());
  }
  for (size_t i = 0; st.ok() && i < session->output_count(); ++i) st = save_output(dir, session->output(i));
  if (!st.ok()) return report_failure("run", st.to_string().c_str());
  std::printf("wrote %zu outputs to %s (%s)\n", session->output_count(), dir.c_str(), precision_name(session->precision()));
  return 0;
}

}  // namespace egp::cli

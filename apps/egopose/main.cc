// egopose: convert, run, benchmark, estimate and demo the HMD-EgoPose runtime.
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "apps/egopose/commands.h"
#ifdef EGP_HAVE_CONVERTER
#include "apps/egopose/convert_command.h"
#endif

namespace {

void print_usage() {
  std::printf(
      "usage: egopose <command> [arguments]     (egopose <command> --help: its options; egopose --version)\n"
      "  convert MODEL.onnx -o MODEL.egp [--precision fp32|fp16] [--dump]\n"
      "                                               ONNX export -> .egp graph (workstation)\n"
      "  run MODEL.egp --input X.npy --output-dir D [--threads N] [--precision P]\n"
      "                                               write D/<output>.npy for every output;\n"
      "                                               X must be finite (NaN/Inf is an error)\n"
      "  bench MODEL.egp [--threads N] [--runs R] [--input X.npy] [--precision P] [--json] [--profile]\n"
      "                                               load/prepare/latency/peak RSS\n"
      "  estimate MODEL.egp --frame FILE --format nv12|i420|bgra|bgr|rgb --width W --height H\n"
      "           [--stride S] [--camera FILE] [--original] [--crop N] [--json] [--threads N] [--precision P]\n"
      "                                               one camera frame -> drill pose + hand joints\n"
      "  demo [--model-dir D] [--threads N] [--precision P] [--frames F] [--async] [--sequence DIR]\n"
      "                                               the bundled model on a generated camera sequence\n"
      "  --threads N: default (0) one per available core; more than that are capped at it\n"
      "  --precision P: auto (default: fp16 where the CPU has FP16 arithmetic and the weights are fp16), fp32, fp16\n"
      "  exit codes: 0 ok, 1 error (the message names the file or value), 2 wrong command line\n");
}

// Every command prints through stdio: a full disk or a closed pipe shows only when the buffer is
// flushed, so the exit code is decided here, after the flush (exit 1 as for any other error).
int checked_stdout(int code) {
  errno = 0;
  if (std::fflush(stdout) == 0 && !std::ferror(stdout)) return code;
  std::fprintf(stderr, "egopose: cannot write standard output: %s\n", errno ? std::strerror(errno) : "write error");
  return 1;
}

int dispatch(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    print_usage();
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::printf("egopose %s (git %s)\n", EGP_VERSION_STRING, EGP_GIT_HASH);
    return 0;
  }
  const char* command = argv[1];
  if (!std::strcmp(command, "convert")) {
#ifdef EGP_HAVE_CONVERTER
    return egp::convert_command_main(argc - 1, argv + 1);
#else
    return egp::cli::report_failure("convert", "this build has no converter (configure with -DEGP_BUILD_CONVERTER=ON)");
#endif
  }
  if (!std::strcmp(command, "run")) return egp::cli::run_command(argc - 2, argv + 2);
  if (!std::strcmp(command, "bench")) return egp::cli::bench_command(argc - 2, argv + 2);
  if (!std::strcmp(command, "demo")) return egp::cli::demo_command(argc - 2, argv + 2);
  if (!std::strcmp(command, "estimate")) return egp::cli::estimate_command(argc - 2, argv + 2);
  std::fprintf(stderr, "egopose: unknown command '%s'\n", command);
  print_usage();
  return 2;
}

}  // namespace

int main(int argc, char** argv) { return checked_stdout(dispatch(argc, argv)); }

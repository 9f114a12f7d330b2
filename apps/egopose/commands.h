// The egopose subcommands. Each takes the arguments after its own name and returns the exit
// code; each prints its own errors to stderr.
#pragma once

#include "apps/egopose/cli_args.h"
#include "platform/engine/pose_engine.h"
#include "runtime/precision.h"

namespace egp::cli {

int run_command(int argc, char** argv);
int bench_command(int argc, char** argv);
int demo_command(int argc, char** argv);
int estimate_command(int argc, char** argv);

// --precision auto|fp32|fp16 of run, bench, estimate and demo (default auto); fails naming the value.
Status precision_option(const Args& args, Precision* out);
// --score-threshold T of estimate and demo: the detection threshold (and the tracker's), in [0, 1);
// without it the engine's default (kDefaultScoreThreshold) stays.
Status score_threshold_option(const Args& args, EngineOptions* options);

// Prints "egopose <command>: <message>" and returns 1.
int report_failure(const char* command, const char* message);

}  // namespace egp::cli

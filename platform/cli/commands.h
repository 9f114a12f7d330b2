// The egopose subcommands. Each takes the arguments after its own name and returns the exit
// code; each prints its own errors to stderr.
#pragma once

namespace egp::cli {

int run_command(int argc, char** argv);
int bench_command(int argc, char** argv);
int demo_command(int argc, char** argv);
int estimate_command(int argc, char** argv);

// Prints "egopose <command>: <message>" and returns 1.
int report_failure(const char* command, const char* message);

}  // namespace egp::cli

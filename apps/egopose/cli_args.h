// The argument parser shared by every egopose subcommand: positionals, `--key value` options,
// `--flag` switches and --help/-h, with errors that name the offending argument. Exit codes
// everywhere: 0 success or --help, 1 a failure (the message names the file or value), 2 a wrong
// command line.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "base/status.h"

namespace egp::cli {

// What one subcommand accepts, and the text of its --help.
struct CommandSpec {
  const char* name;      // "run"
  const char* synopsis;  // "egopose run MODEL.egp --input X.npy --output-dir D [--threads N]"
  const char* help;      // what it does, each option, what it writes, exit codes
  std::set<std::string> options;  // `--key value` (or --key=value)
  std::set<std::string> flags;    // `--flag`
};

class Args;

// The one command-line entry of every subcommand: parses argv against `spec`. Returns -1 when
// the command should run; otherwise the exit code to return at once: 0 after printing --help
// (or -h) to stdout, 2 after printing a usage error (unknown option, missing value) to stderr.
int parse_command_line(const CommandSpec& spec, int argc, char** argv, Args* out);

// Prints "egopose <command>: <message>", the synopsis and a pointer to --help; returns 2.
int usage_error(const CommandSpec& spec, const std::string& message);

class Args {
 public:
  // `options` take a value, `flags` do not; anything else starting with "--" is an error.
  static Status parse(int argc, char** argv, const std::set<std::string>& options, const std::set<std::string>& flags,
                      Args* out);

  const std::vector<std::string>& positional() const { return positional_; }
  bool help() const { return help_; }
  bool has(const std::string& key) const { return values_.count(key) > 0; }
  std::string get(const std::string& key, const std::string& fallback = "") const;
  // Integer option within [lo, hi]; fails naming the option.
  Status get_int(const std::string& key, int fallback, int lo, int hi, int* out) const;

 private:
  std::vector<std::string> positional_;
  std::map<std::string, std::string> values_;
  bool help_ = false;
};

}  // namespace egp::cli

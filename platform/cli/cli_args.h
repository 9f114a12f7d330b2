// A small argument parser shared by the egopose subcommands: positionals, `--key value`
// options and `--flag` switches, with errors that name the offending argument.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "runtime/status.h"

namespace egp::cli {

class Args {
 public:
  // `options` take a value, `flags` do not; anything else starting with "--" is an error.
  static Status parse(int argc, char** argv, const std::set<std::string>& options, const std::set<std::string>& flags,
                      Args* out);

  const std::vector<std::string>& positional() const { return positional_; }
  bool has(const std::string& key) const { return values_.count(key) > 0; }
  std::string get(const std::string& key, const std::string& fallback = "") const;
  // Integer option within [lo, hi]; fails naming the option.
  Status get_int(const std::string& key, int fallback, int lo, int hi, int* out) const;

 private:
  std::vector<std::string> positional_;
  std::map<std::string, std::string> values_;
};

}  // namespace egp::cli

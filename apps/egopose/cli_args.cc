#include "apps/egopose/cli_args.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>

namespace egp::cli {

Status Args::parse(int argc, char** argv, const std::set<std::string>& options, const std::set<std::string>& flags,
                   Args* out) {
  *out = Args();
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      out->help_ = true;
    } else if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
      std::string key = a.substr(2), value;
      const size_t eq = key.find('=');
      if (eq != std::string::npos) {
        value = key.substr(eq + 1);
        key.resize(eq);
      }
      if (flags.count(key)) {
        out->values_[key] = "1";
      } else if (options.count(key)) {
        if (eq == std::string::npos) {
          if (i + 1 >= argc) return invalid_argument("option --" + key + " needs a value");
          value = argv[++i];
        }
        out->values_[key] = value;
      } else {
        return invalid_argument("unknown option '" + a + "'");
      }
    } else if (a == "-o" && options.count("output")) {
      if (i + 1 >= argc) return invalid_argument("option -o needs a value");
      out->values_["output"] = argv[++i];
    } else {
      out->positional_.push_back(a);
    }
  }
  return Status();
}

std::string Args::get(const std::string& key, const std::string& fallback) const {
  auto it = values_.find(key);
  return it == values_.end() ? fallback : it->second;
}

Status Args::get_int(const std::string& key, int fallback, int lo, int hi, int* out) const {
  auto it = values_.find(key);
  if (it == values_.end()) {
    *out = fallback;
    return Status();
  }
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(it->second.c_str(), &end, 10);
  if (errno || end == it->second.c_str() || *end || v < lo || v > hi)
    return invalid_argument("--" + key + " must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi) +
                            ", got '" + it->second + "'");
  *out = static_cast<int>(v);
  return Status();
}

int usage_error(const CommandSpec& spec, const std::string& message) {
  std::fprintf(stderr, "egopose %s: %s\nusage: %s\n(egopose %s --help says more)\n", spec.name, message.c_str(),
               spec.synopsis, spec.name);
  return 2;
}

int parse_command_line(const CommandSpec& spec, int argc, char** argv, Args* out) {
  const Status st = Args::parse(argc, argv, spec.options, spec.flags, out);
  if (out->help()) {
    std::printf("usage: %s\n\n%s", spec.synopsis, spec.help);
    return 0;
  }
  if (!st.ok()) return usage_error(spec, st.message());
  return -1;
}

}  // namespace egp::cli

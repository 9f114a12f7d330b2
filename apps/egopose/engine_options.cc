// The options that estimate and demo (and run/bench for --precision) share.
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "apps/egopose/commands.h"

namespace egp::cli {

Status precision_option(const Args& args, Precision* out) {
  const std::string name = args.get("precision", "auto");
  if (!parse_precision(name, out)) return invalid_argument("--precision must be auto, fp32 or fp16, got '" + name + "'");
  return Status();
}

Status score_threshold_option(const Args& args, EngineOptions* options) {
  if (!args.has("score-threshold")) return Status();
  const std::string text = args.get("score-threshold");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (errno || end == text.c_str() || *end || !std::isfinite(v) || v < 0.0 || v >= 1.0)
    return invalid_argument("--score-threshold must be a number in [0, 1), got '" + text + "'");
  options->post.score_threshold = static_cast<float>(v);
  options->tracking.min_score = static_cast<float>(v);  // the track follows what is reported
  return Status();
}

}  // namespace egp::cli

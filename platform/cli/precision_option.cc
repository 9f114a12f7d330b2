#include "platform/cli/commands.h"

namespace egp::cli {

Status precision_option(const Args& args, Precision* out) {
  const std::string name = args.get("precision", "auto");
  if (!parse_precision(name, out)) return invalid_argument("--precision must be auto, fp32 or fp16, got '" + name + "'");
  return Status();
}

}  // namespace egp::cli

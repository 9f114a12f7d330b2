#include "runtime/precision.h"

#include "kernels/isa.h"

namespace egp {

const char* precision_name(Precision p) {
  switch (p) {
    case Precision::kAuto: return "auto";
    case Precision::kFp32: return "fp32";
    case Precision::kFp16: return "fp16";
  }
  return "unknown";
}

bool parse_precision(const std::string& name, Precision* out) {
  for (Precision p : {Precision::kAuto, Precision::kFp32, Precision::kFp16}) {
    if (name == precision_name(p)) {
      *out = p;
      return true;
    }
  }
  return false;
}

bool fp16_arithmetic_supported() { return kernels::fp16_arithmetic_available(); }

Status resolve_precision(Precision requested, const Model& model, Precision* out) {
  switch (requested) {
    case Precision::kFp32:
      *out = Precision::kFp32;
      return Status();
    case Precision::kAuto:
      *out = fp16_arithmetic_supported() && model.has_half_weights() ? Precision::kFp16 : Precision::kFp32;
      return Status();
    case Precision::kFp16:
      if (!fp16_arithmetic_supported())
        return unsupported("precision fp16: this CPU has no FP16 arithmetic (ARMv8.2 FEAT_FP16); use auto or fp32");
      *out = Precision::kFp16;
      return Status();
  }
  return invalid_argument("unknown precision " + std::to_string(static_cast<int>(requested)));
}

}  // namespace egp

// The arithmetic precision a session computes its convolutions and kernels in. Inputs and
// outputs are float32 whatever the precision; only the weights' storage (`egopose convert
// --precision`) and what happens between the ops change.
#pragma once

#include <string>

#include "base/status.h"
#include "runtime/model.h"

namespace egp {

enum class Precision {
  kAuto,  // fp16 where the CPU has FP16 arithmetic and the model stores fp16 weights, else fp32
  kFp32,  // fp32 arithmetic; fp16 weights are widened to fp32 at prepare
  kFp16,  // fp16 arithmetic; fails on a CPU (or build) without it
};

// "auto", "fp32", "fp16" (the --precision values).
const char* precision_name(Precision p);
bool parse_precision(const std::string& name, Precision* out);

// True when sessions can compute in fp16 here: the CPU has FP16 arithmetic (ARMv8.2 FEAT_FP16).
bool fp16_arithmetic_supported();

// What a session of `model` runs in for `requested`: kFp32 or kFp16 (never kAuto). kFp16 on a
// CPU without FP16 arithmetic is kUnsupported, naming why.
Status resolve_precision(Precision requested, const Model& model, Precision* out);

}  // namespace egp

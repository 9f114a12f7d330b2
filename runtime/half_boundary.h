// The float32 edges of an fp16 session. Between the ops every tensor holds IEEE halves (in the
// arena slots the fp32 plan made, which are twice what halves need); the caller's input and the
// outputs stay float32. Prepare gives the ops a half copy of the input and a half shadow of every
// graph output (and of its views); run converts the input in before the first op and the
// outputs out after the last, with XNNPACK's converters. Nothing is allocated at run.
#pragma once

#include <pthreadpool.h>

#include <cstdint>
#include <vector>

#include "runtime/model.h"
#include "runtime/ops/xnn_convolution.h"

namespace egp {

class HalfBoundary {
 public:
  HalfBoundary() = default;
  ~HalfBoundary();
  HalfBoundary(const HalfBoundary&) = delete;
  HalfBoundary& operator=(const HalfBoundary&) = delete;

  // `tensor_data` holds the fp32 plan's addresses (nullptr = not stored); on return the ops'
  // addresses: views re-offset for 2-byte elements, the input and the outputs (and their views)
  // moved to the half buffers. `io_data` (the same addresses on entry) gets the caller's fp32
  // input moved to a buffer of its own: the plan lets later tensors reuse the input's arena
  // bytes, which would now receive halves. The fp32 output slots stay in the arena.
  Status prepare(const fb::Model& graph, std::vector<float*>* tensor_data, std::vector<float*>* io_data, pthreadpool_t pool);
  Status convert_input(pthreadpool_t pool);
  Status convert_outputs(pthreadpool_t pool);

 private:
  void* buffer_ = nullptr;  // the half input, then every output's shadow
  size_t buffer_bytes_ = 0;
  XnnOperator input_convert_;
  std::vector<XnnOperator> output_converts_;
};

}  // namespace egp

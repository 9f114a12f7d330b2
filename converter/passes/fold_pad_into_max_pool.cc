// Zero Pad -> MaxPool folding. F.pad + MaxPool pads with zeros, not the -inf an ONNX MaxPool pad
// means (this is the Pad+MaxPool fusion ONNX Runtime gets wrong), so the result is a MaxPool2D
// with pad_value ZERO. A pool that already has -inf padding of its own cannot take zeros as well
// and is left alone.
#include "converter/passes/passes.h"
#include "converter/passes/pattern_utils.h"

namespace egp::convert {

namespace {

bool takes_zero_pad(const Node& consumer) {
  if (!consumer.is_egp(egp_op::kMaxPool2D)) return false;
  const bool own_pads = consumer.attr_ints("pads", {0, 0, 0, 0}) != std::vector<int64_t>{0, 0, 0, 0};
  return !own_pads || consumer.attr_int("pad_value", 0) == static_cast<int64_t>(PadValue::kZero);
}

void pad_with_zeros(Node& pool) { pool.set_int("pad_value", static_cast<int64_t>(PadValue::kZero)); }

}  // namespace

Status fold_pad_into_max_pool(Graph& graph) {
  fold_zero_pad_into(graph, takes_zero_pad, pad_with_zeros);
  return Status::ok_status();
}

}  // namespace egp::convert

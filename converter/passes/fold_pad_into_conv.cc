// Zero Pad -> conv folding. The network pads every conv with F.pad(x, ..., value=0) instead of the
// conv's own padding; zero padding is exactly what a conv's explicit pads mean, so the amounts
// move into (top, left, bottom, right) of each consuming Conv2D/DepthwiseConv2D.
#include "converter/passes/passes.h"
#include "converter/passes/pattern_utils.h"

namespace egp::convert {

Status fold_pad_into_conv(Graph& graph) {
  fold_zero_pad_into(graph, [](const Node& consumer) { return consumer.is_egp_conv(); }, nullptr);
  return Status::ok_status();
}

}  // namespace egp::convert

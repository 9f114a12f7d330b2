#include "runtime/op_cost.h"

namespace egp {
namespace {

uint64_t elements(const fb::Model& g, int32_t tensor) {
  uint64_t n = 1;
  for (int32_t d : *g.tensors()->Get(static_cast<uint32_t>(tensor))->shape()) n *= static_cast<uint64_t>(d);
  return n;
}

}  // namespace

uint64_t op_cost(const fb::Op& op, const fb::Model& g) {
  const uint64_t out = elements(g, op.outputs()->Get(0));
  switch (op.params_type()) {
    case fb::OpParams::Conv2D: {
      const auto* p = op.params_as_Conv2D();
      const auto* in_shape = g.tensors()->Get(static_cast<uint32_t>(op.inputs()->Get(0)))->shape();
      const uint64_t cin = static_cast<uint64_t>(in_shape->Get(in_shape->size() - 1)) / static_cast<uint64_t>(p->groups());
      return out * cin * static_cast<uint64_t>(p->kernel_h() * p->kernel_w());
    }
    case fb::OpParams::DepthwiseConv2D: {
      const auto* p = op.params_as_DepthwiseConv2D();
      return out * static_cast<uint64_t>(p->kernel_h() * p->kernel_w());
    }
    case fb::OpParams::GlobalAveragePool:
      return elements(g, op.inputs()->Get(0));
    default: {
      uint64_t touched = out;
      for (int32_t t : *op.inputs()) touched += elements(g, t);
      return touched;
    }
  }
}

bool worth_parallel(const fb::Op& op, const fb::Model& g) {
  uint64_t threshold = uint64_t{1} << 18;
  if (op.params_type() == fb::OpParams::WeightedSum) threshold = uint64_t{1} << 12;
  if (op.params_type() == fb::OpParams::DepthwiseConv2D) threshold = uint64_t{1} << 16;
  if (op.params_type() == fb::OpParams::GlobalAveragePool) threshold = uint64_t{1} << 14;
  return op_cost(op, g) >= threshold;
}

}  // namespace egp

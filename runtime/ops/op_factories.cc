#include "runtime/ops/op_factories.h"

namespace egp {

// Every params type of the schema has a line in ops.inc.
constexpr int kListedOps = 0
#define EGP_OP(params_type, factory) +1
#include "runtime/ops/ops.inc"
#undef EGP_OP
    ;
static_assert(kListedOps == static_cast<int>(fb::OpParams::MAX), "ops.inc lacks an op type of egp.fbs");

Status create_prepared_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  switch (ctx.op->params_type()) {
#define EGP_OP(params_type, factory) \
  case fb::OpParams::params_type:    \
    return factory(ctx, out);
#include "runtime/ops/ops.inc"
#undef EGP_OP
    default:
      return unsupported(ctx.describe() + ": no implementation for this op type");
  }
}

}  // namespace egp

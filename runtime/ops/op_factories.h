// One factory per op type; Session picks the factory from the op's params type via ops.inc.
#pragma once

#include "runtime/ops/prepared_op.h"

namespace egp {

#define EGP_OP(params_type, factory) Status factory(const OpContext& ctx, std::unique_ptr<PreparedOp>* out);
#include "runtime/ops/ops.inc"
#undef EGP_OP

// Creates the PreparedOp for ctx.op, dispatching on its params type.
Status create_prepared_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out);

}  // namespace egp

// Upsample (nearest, 2x): our row-parallel kernel.
#include "runtime/ops/op_factories.h"
#include "runtime/ops/row_parallel_op.h"

namespace egp {

Status create_upsample_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  const fb::Tensor& in = ctx.input_tensor(0);
  const fb::Tensor& o = ctx.output_tensor();
  const kernels::Upsample2xParams p{tensor_dim(in, 1), tensor_dim(in, 2), tensor_dim(in, 3), tensor_dim(o, 1), tensor_dim(o, 2)};
  *out = make_row_parallel<kernels::Upsample2xParams, &kernels::KernelTable::upsample2x_nearest,
                           &kernels::HalfKernelTable::upsample2x_nearest>(ctx, p);
  return Status();
}

}  // namespace egp

// A kernel that writes output rows [begin, end) of its params' output, split by rows over the
// pool: the shape of the zero-padded max-pool and the nearest 2x upsample.
#pragma once

#include <memory>

#include "kernels/kernel_table.h"
#include "runtime/ops/op_factories.h"

namespace egp {

// Output rows per parallel tile for the spatial kernels: small maps still split across threads.
constexpr size_t kRowTile = 2;

// A kernel that writes output rows [begin, end) given its params: split by rows over the pool.
// Element is float (kernels::KernelTable) or uint16_t halves (kernels::HalfKernelTable).
template <typename Params, typename Element>
using RowKernelFn = void (*)(const Params&, const Element*, Element*, int, int);

template <typename Params, typename Element, typename Table, RowKernelFn<Params, Element> Table::*Kernel>
class RowParallelOp final : public PreparedOp {
 public:
  RowParallelOp(const Params& p, const Element* in, Element* out, const Table* k) : p_(p), in_(in), out_(out), k_(k) {}
  Status run(pthreadpool_t pool) override {
    parallel_for(pool, static_cast<size_t>(p_.out_h), kRowTile, tile, this);
    return Status();
  }

 private:
  static void tile(void* self, size_t begin, size_t count) {
    auto* op = static_cast<RowParallelOp*>(self);
    (op->k_->*Kernel)(op->p_, op->in_, op->out_, static_cast<int>(begin), static_cast<int>(begin + count));
  }
  Params p_;
  const Element* in_;
  Element* out_;
  const Table* k_;
};

// Creates the float or the half twin of a row-parallel op for ctx's precision.
template <typename Params, RowKernelFn<Params, float> kernels::KernelTable::*Kernel,
          RowKernelFn<Params, uint16_t> kernels::HalfKernelTable::*HalfKernel>
std::unique_ptr<PreparedOp> make_row_parallel(const OpContext& ctx, const Params& p) {
  if (ctx.half)
    return std::make_unique<RowParallelOp<Params, uint16_t, kernels::HalfKernelTable, HalfKernel>>(
        p, ctx.input_half(0), ctx.output_half(), ctx.half_kernels);
  return std::make_unique<RowParallelOp<Params, float, kernels::KernelTable, Kernel>>(p, ctx.input(0), ctx.output(), ctx.kernels);
}

}  // namespace egp

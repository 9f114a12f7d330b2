// Copy: the converter's general data movement (transpose, slice, gather, expand, concat), one
// strided block per piece. Prepare resolves addresses and coalesces each block into its fewest
// dimensions; run splits each block's outermost dimension into tiles over the pool.
#include <algorithm>
#include <vector>

#include "runtime/ops/activation_pass.h"
#include "runtime/ops/op_factories.h"

namespace egp {
namespace {

struct PreparedPiece {
  kernels::StridedCopyParams params;
  const float* src;
  float* dst;
  kernels::StridedCopyFn copy;
  size_t rows_per_tile;
};

class CopyOp final : public PreparedOp {
 public:
  explicit CopyOp(std::vector<PreparedPiece> pieces) : pieces_(std::move(pieces)) {}
  Status run(pthreadpool_t pool) override {
    for (PreparedPiece& piece : pieces_) {
      parallel_for(pool, static_cast<size_t>(piece.params.dims[0]), piece.rows_per_tile, tile, &piece);
    }
    return Status();
  }

 private:
  static void tile(void* context, size_t begin, size_t count) {
    const auto* p = static_cast<const PreparedPiece*>(context);
    p->copy(p->params, p->src, p->dst, static_cast<int64_t>(begin), static_cast<int64_t>(begin + count));
  }
  std::vector<PreparedPiece> pieces_;
};

}  // namespace

Status create_copy_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  if (ctx.half)
    return unsupported(ctx.describe() + ": the general data movement (Copy) has no fp16 path yet; run with precision fp32");
  // Model::load checked every piece: input index, rank, and that all addresses lie inside.
  const auto* pieces = ctx.op->params_as_Copy()->pieces();
  std::vector<PreparedPiece> prepared;
  prepared.reserve(pieces->size());
  for (const fb::CopyPiece* piece : *pieces) {
    PreparedPiece p;
    p.params.rank = static_cast<int>(piece->dims()->size());
    for (int d = 0; d < p.params.rank; ++d) {
      p.params.dims[d] = piece->dims()->Get(static_cast<uint32_t>(d));
      p.params.src_strides[d] = piece->src_strides()->Get(static_cast<uint32_t>(d));
      p.params.dst_strides[d] = piece->dst_strides()->Get(static_cast<uint32_t>(d));
    }
    kernels::coalesce_strided_copy(&p.params);
    p.src = ctx.input(static_cast<uint32_t>(piece->input())) + piece->src_offset();
    p.dst = ctx.output() + piece->dst_offset();
    p.copy = ctx.kernels->strided_copy;
    int64_t row = 1;
    for (int d = 1; d < p.params.rank; ++d) row *= p.params.dims[d];
    p.rows_per_tile = std::max<size_t>(1, kElementwiseTile / static_cast<size_t>(row));
    prepared.push_back(p);
  }
  *out = std::make_unique<CopyOp>(std::move(prepared));
  return Status();
}

}  // namespace egp

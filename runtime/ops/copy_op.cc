// Copy: the converter's general data movement (transpose, slice, gather, expand, concat), one
// strided block per piece. Prepare resolves addresses and coalesces each block into its fewest
// dimensions; run splits each block's outermost dimension into tiles over the pool.
#include <algorithm>
#include <vector>

#include "runtime/ops/activation_pass.h"
#include "runtime/ops/op_factories.h"

namespace egp {
namespace {

// Element is float (an fp32 session) or uint16_t halves (fp16), moved bit for bit.
template <typename Element>
struct PreparedPiece {
  kernels::StridedCopyParams params;
  const Element* src;
  Element* dst;
  void (*copy)(const kernels::StridedCopyParams&, const Element*, Element*, int64_t, int64_t);
  size_t rows_per_tile;
};

template <typename Element>
class CopyOp final : public PreparedOp {
 public:
  explicit CopyOp(std::vector<PreparedPiece<Element>> pieces) : pieces_(std::move(pieces)) {}
  Status run(pthreadpool_t pool) override {
    for (PreparedPiece<Element>& piece : pieces_) {
      parallel_for(pool, static_cast<size_t>(piece.params.dims[0]), piece.rows_per_tile, tile, &piece);
    }
    return Status();
  }

 private:
  static void tile(void* context, size_t begin, size_t count) {
    const auto* p = static_cast<const PreparedPiece<Element>*>(context);
    p->copy(p->params, p->src, p->dst, static_cast<int64_t>(begin), static_cast<int64_t>(begin + count));
  }
  std::vector<PreparedPiece<Element>> pieces_;
};

// The op's pieces over tensors of Element (the arena holds halves in an fp16 session), copied by
// `copy`.
template <typename Element>
std::unique_ptr<PreparedOp> make_copy_op(const OpContext& ctx,
                                         void (*copy)(const kernels::StridedCopyParams&, const Element*, Element*, int64_t,
                                                      int64_t)) {
  // Model::load checked every piece: input index, rank, and that all addresses lie inside.
  const auto* pieces = ctx.op->params_as_Copy()->pieces();
  std::vector<PreparedPiece<Element>> prepared;
  prepared.reserve(pieces->size());
  for (const fb::CopyPiece* piece : *pieces) {
    PreparedPiece<Element> p;
    p.params.rank = static_cast<int>(piece->dims()->size());
    for (int d = 0; d < p.params.rank; ++d) {
      p.params.dims[d] = piece->dims()->Get(static_cast<uint32_t>(d));
      p.params.src_strides[d] = piece->src_strides()->Get(static_cast<uint32_t>(d));
      p.params.dst_strides[d] = piece->dst_strides()->Get(static_cast<uint32_t>(d));
    }
    kernels::coalesce_strided_copy(&p.params);
    p.src = reinterpret_cast<const Element*>(ctx.input(static_cast<uint32_t>(piece->input()))) + piece->src_offset();
    p.dst = reinterpret_cast<Element*>(ctx.output()) + piece->dst_offset();
    p.copy = copy;
    int64_t row = 1;
    for (int d = 1; d < p.params.rank; ++d) row *= p.params.dims[d];
    p.rows_per_tile = std::max<size_t>(1, kElementwiseTile / static_cast<size_t>(row));
    prepared.push_back(p);
  }
  return std::make_unique<CopyOp<Element>>(std::move(prepared));
}

}  // namespace

Status create_copy_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  *out = ctx.half ? make_copy_op<uint16_t>(ctx, ctx.half_kernels->strided_copy) : make_copy_op<float>(ctx, ctx.kernels->strided_copy);
  return Status();
}

}  // namespace egp

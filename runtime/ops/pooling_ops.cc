// Pooling ops: MaxPool2D (zero-padded, ours, row-parallel; -inf padded, XNNPACK's) and
// GlobalAveragePool.
#include <xnnpack.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "kernels/half.h"
#include "runtime/ops/op_factories.h"
#include "runtime/ops/row_parallel_op.h"
#include "runtime/ops/xnn_convolution.h"

namespace egp {
namespace {

class XnnRunOp final : public PreparedOp {
 public:
  explicit XnnRunOp(XnnOperator op) : op_(std::move(op)) {}
  Status run(pthreadpool_t pool) override {
    return run_xnn_operator(op_.get(), pool);
  }

 private:
  XnnOperator op_;
};

// Pixels per chunk of the SE squeeze at least; at most kMaxPoolChunks chunks.
constexpr size_t kMinChunkPixels = 256;
constexpr size_t kMaxPoolChunks = 8;

// The SE squeeze in pixel chunks: each chunk's mean, then their pixel-weighted sum. Split by
// pixels, each thread reads the rows it wrote in the op before (a serial squeeze at 2 threads
// pulled half of a 1.5-2 MB map from the other core, and the Mul after it paid for the shared
// lines again). The chunks depend only on the shape, so every thread count gives the same bits.
template <typename Element, typename Table>
class GlobalAveragePoolOp final : public PreparedOp {
 public:
  GlobalAveragePoolOp(const Element* in, size_t pixels, int channels, Element* out, const Table* k)
      : in_(in), pixels_(pixels), channels_(channels), out_(out), k_(k) {
    chunks_ = std::min(kMaxPoolChunks, std::max<size_t>(1, pixels / kMinChunkPixels));
    chunk_pixels_ = (pixels + chunks_ - 1) / chunks_;
    chunks_ = (pixels + chunk_pixels_ - 1) / chunk_pixels_;
    if (chunks_ > 1) means_.resize(chunks_ * static_cast<size_t>(channels));  // at prepare: run never allocates
  }
  Status run(pthreadpool_t pool) override {
    if (chunks_ == 1) {
      k_->global_average_pool(in_, pixels_, channels_, out_, 0, channels_);
      return Status();
    }
    parallel_for(pool, chunks_, 1, chunk_means, this);
    const size_t c_count = static_cast<size_t>(channels_);
    for (size_t c = 0; c < c_count; ++c) {
      float sum = 0;
      for (size_t k = 0; k < chunks_; ++k) sum += kernels::to_float(means_[k * c_count + c]) * static_cast<float>(pixels_in(k));
      out_[c] = kernels::from_float<Element>(sum / static_cast<float>(pixels_));
    }
    return Status();
  }

 private:
  size_t pixels_in(size_t chunk) const { return std::min(chunk_pixels_, pixels_ - chunk * chunk_pixels_); }
  static void chunk_means(void* self, size_t begin, size_t count) {
    auto* p = static_cast<GlobalAveragePoolOp*>(self);
    const size_t c_count = static_cast<size_t>(p->channels_);
    for (size_t k = begin; k < begin + count; ++k)
      p->k_->global_average_pool(p->in_ + k * p->chunk_pixels_ * c_count, p->pixels_in(k), p->channels_,
                             p->means_.data() + k * c_count, 0, p->channels_);
  }
  const Element* in_;
  size_t pixels_;
  int channels_;
  Element* out_;
  const Table* k_;
  size_t chunks_ = 1, chunk_pixels_ = 0;
  std::vector<Element> means_;  // [chunk][channel]
};

}  // namespace

Status create_max_pool2d_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  const auto* p = ctx.op->params_as_MaxPool2D();
  const fb::Tensor& in = ctx.input_tensor(0);
  const int h = tensor_dim(in, 1), w = tensor_dim(in, 2), c = tensor_dim(in, 3);
  if (p->pad_value() == fb::PadValue::ZERO) {
    const kernels::MaxPoolParams mp = kernels::maxpool_params_explicit(
        h, w, c, p->kernel_h(), p->kernel_w(), p->stride_h(), p->stride_w(), p->pad_top(), p->pad_left(), p->pad_bottom(),
        p->pad_right());
    *out = make_row_parallel<kernels::MaxPoolParams, &kernels::KernelTable::maxpool2d_zero,
                             &kernels::HalfKernelTable::maxpool2d_zero>(ctx, mp);
    return Status();
  }
  const float inf = std::numeric_limits<float>::infinity();
  xnn_operator_t op = nullptr;
  auto create = [&](auto create_fn) {
    return create_fn(static_cast<uint32_t>(p->pad_top()), static_cast<uint32_t>(p->pad_right()),
                     static_cast<uint32_t>(p->pad_bottom()), static_cast<uint32_t>(p->pad_left()),
                     static_cast<uint32_t>(p->kernel_h()), static_cast<uint32_t>(p->kernel_w()),
                     static_cast<uint32_t>(p->stride_h()), static_cast<uint32_t>(p->stride_w()), 1, 1, static_cast<size_t>(c),
                     static_cast<size_t>(c), static_cast<size_t>(c), -inf, inf, kXnnOperatorFlags, &op);
  };
  const size_t hs = static_cast<size_t>(h), ws = static_cast<size_t>(w);
  if (ctx.half) {
    EGP_RETURN_IF_ERROR(xnn_check(create(xnn_create_max_pooling2d_nhwc_f16), ctx, "xnn_create_max_pooling2d_nhwc_f16"));
  } else {
    EGP_RETURN_IF_ERROR(xnn_check(create(xnn_create_max_pooling2d_nhwc_f32), ctx, "xnn_create_max_pooling2d_nhwc_f32"));
  }
  XnnOperator owned(op);
  if (ctx.half) {
    EGP_RETURN_IF_ERROR(xnn_check(xnn_setup_max_pooling2d_nhwc_f16(op, 1, hs, ws, ctx.input_half(0), ctx.output_half(), ctx.threadpool),
                                  ctx, "xnn_setup_max_pooling2d_nhwc_f16"));
  } else {
    EGP_RETURN_IF_ERROR(xnn_check(xnn_setup_max_pooling2d_nhwc_f32(op, 1, hs, ws, ctx.input(0), ctx.output(), ctx.threadpool),
                                  ctx, "xnn_setup_max_pooling2d_nhwc_f32"));
  }
  *out = std::make_unique<XnnRunOp>(std::move(owned));
  return Status();
}

Status create_global_average_pool_op(const OpContext& ctx, std::unique_ptr<PreparedOp>* out) {
  const fb::Tensor& in = ctx.input_tensor(0);
  const size_t pixels = static_cast<size_t>(tensor_dim(in, 1)) * static_cast<size_t>(tensor_dim(in, 2));
  if (ctx.half) {
    *out = std::make_unique<GlobalAveragePoolOp<uint16_t, kernels::HalfKernelTable>>(ctx.input_half(0), pixels, tensor_dim(in, 3),
                                                                                    ctx.output_half(), ctx.half_kernels);
  } else {
    *out = std::make_unique<GlobalAveragePoolOp<float, kernels::KernelTable>>(ctx.input(0), pixels, tensor_dim(in, 3),
                                                                             ctx.output(), ctx.kernels);
  }
  return Status();
}

}  // namespace egp

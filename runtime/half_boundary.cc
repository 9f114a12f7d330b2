#include "runtime/half_boundary.h"

#include <xnnpack.h>

#include "runtime/arena_plan.h"
#include "runtime/ops/prepared_op.h"
#include "runtime/page_memory.h"

namespace egp {
namespace {

size_t align_up(size_t v, size_t a) { return (v + a - 1) / a * a; }

// Rows x channels of a tensor as XNNPACK's converters see it (channels = the last dimension).
void rows_and_channels(const fb::Tensor& t, size_t* rows, size_t* channels) {
  *channels = static_cast<size_t>(t.shape()->Get(t.shape()->size() - 1));
  *rows = tensor_elements(t) / *channels;
}

Status xnn_ok(xnn_status s, const char* call) {
  if (s == xnn_status_success) return Status();
  return internal_error(std::string("fp16 session: ") + call + " failed with XNNPACK status " + std::to_string(s));
}

}  // namespace

HalfBoundary::~HalfBoundary() {
  input_convert_.reset();
  output_converts_.clear();
  free_pages(buffer_, buffer_bytes_);
}

Status HalfBoundary::prepare(const fb::Model& g, std::vector<float*>* tensor_data, std::vector<float*>* io_data,
                             pthreadpool_t pool) {
  std::vector<float*>& data = *tensor_data;
  const int32_t input = g.inputs()->Get(0);
  const size_t input_elements = tensor_elements(*g.tensors()->Get(static_cast<uint32_t>(input)));
  // Layout: the fp32 input, its halves, then each stored output's halves, each with the tensors' slack.
  std::vector<size_t> offset(data.size(), 0);
  size_t bytes = align_up(input_elements * 4 + kTensorSlackBytes, kArenaAlignment);
  auto reserve = [&](int32_t t) {
    offset[static_cast<size_t>(t)] = bytes;
    bytes = align_up(bytes + tensor_elements(*g.tensors()->Get(static_cast<uint32_t>(t))) * 2 + kTensorSlackBytes,
                     kArenaAlignment);
  };
  reserve(input);
  std::vector<int32_t> outputs;  // stored outputs; a view output lives in its base's bytes
  for (int32_t t : *g.outputs()) {
    if (!data[static_cast<size_t>(t)]) continue;  // not requested and not needed: never written
    outputs.push_back(t);
    if (g.tensors()->Get(static_cast<uint32_t>(t))->view_of() < 0) reserve(t);
  }
  buffer_bytes_ = bytes;
  buffer_ = allocate_pages(bytes, /*populate=*/true);
  if (!buffer_) return Status(StatusCode::kOutOfMemory, "cannot allocate the fp16 session's " + std::to_string(bytes) + " bytes of input and output halves");
  char* base = static_cast<char*>(buffer_);

  (*io_data)[static_cast<size_t>(input)] = static_cast<float*>(buffer_);
  const std::vector<float*> fp32 = *io_data;  // the converters' float ends
  auto half_at = [&](int32_t t) { return reinterpret_cast<float*>(base + offset[static_cast<size_t>(t)]); };
  data[static_cast<size_t>(input)] = half_at(input);
  for (int32_t t : outputs)
    if (g.tensors()->Get(static_cast<uint32_t>(t))->view_of() < 0) data[static_cast<size_t>(t)] = half_at(t);
  // Views address their base's elements, now 2 bytes each.
  for (uint32_t v = 0; v < g.tensors()->size(); ++v) {
    const fb::Tensor* t = g.tensors()->Get(v);
    if (t->view_of() < 0 || !data[v]) continue;
    data[v] = reinterpret_cast<float*>(reinterpret_cast<char*>(data[static_cast<size_t>(t->view_of())]) + t->view_offset() * 2);
  }

  size_t rows, channels;
  xnn_operator_t op = nullptr;
  rows_and_channels(*g.tensors()->Get(static_cast<uint32_t>(input)), &rows, &channels);
  EGP_RETURN_IF_ERROR(xnn_ok(xnn_create_convert_nc_f32_f16(channels, channels, channels, kXnnOperatorFlags, &op),
                             "xnn_create_convert_nc_f32_f16"));
  input_convert_ = XnnOperator(op);
  EGP_RETURN_IF_ERROR(xnn_ok(xnn_setup_convert_nc_f32_f16(op, rows, fp32[static_cast<size_t>(input)],
                                                          data[static_cast<size_t>(input)], pool),
                             "xnn_setup_convert_nc_f32_f16"));
  for (int32_t t : outputs) {
    rows_and_channels(*g.tensors()->Get(static_cast<uint32_t>(t)), &rows, &channels);
    op = nullptr;
    EGP_RETURN_IF_ERROR(xnn_ok(xnn_create_convert_nc_f16_f32(channels, channels, channels, kXnnOperatorFlags, &op),
                               "xnn_create_convert_nc_f16_f32"));
    output_converts_.emplace_back(op);
    EGP_RETURN_IF_ERROR(xnn_ok(xnn_setup_convert_nc_f16_f32(op, rows, data[static_cast<size_t>(t)], fp32[static_cast<size_t>(t)], pool),
                               "xnn_setup_convert_nc_f16_f32"));
  }
  return Status();
}

Status HalfBoundary::convert_input(pthreadpool_t pool) { return run_xnn_operator(input_convert_.get(), pool); }

Status HalfBoundary::convert_outputs(pthreadpool_t pool) {
  for (const XnnOperator& op : output_converts_) EGP_RETURN_IF_ERROR(run_xnn_operator(op.get(), pool));
  return Status();
}

}  // namespace egp

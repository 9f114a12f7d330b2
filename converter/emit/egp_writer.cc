#include "converter/emit/egp_writer.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <unordered_map>

#include "base/half_float.h"
#include "runtime/format/egp_generated.h"
#include "runtime/format/file_header.h"
#include "runtime/model.h"

namespace egp::convert {
namespace {

uint64_t align_up(uint64_t v, uint64_t a) { return (v + a - 1) / a * a; }

// Little-endian float32 bytes, independent of the host.
std::vector<uint8_t> float_bytes(const std::vector<float>& values) {
  std::vector<uint8_t> out(values.size() * 4);
  for (size_t i = 0; i < values.size(); ++i) {
    uint32_t u;
    std::memcpy(&u, &values[i], 4);
    for (int b = 0; b < 4; ++b) out[i * 4 + b] = static_cast<uint8_t>(u >> (8 * b));
  }
  return out;
}

// Little-endian IEEE half bytes; fails naming the value when one does not fit.
Status half_bytes(const std::vector<float>& values, const std::string& what, std::vector<uint8_t>* out) {
  out->resize(values.size() * 2);
  for (size_t i = 0; i < values.size(); ++i) {
    const uint16_t h = float_to_half_bits(values[i]);
    if (!half_bits_finite(h))
      return unsupported(what + ": element " + std::to_string(i) + " = " + std::to_string(values[i]) +
                         " does not fit fp16 (|w| <= 65504); convert with --precision fp32");
    (*out)[i * 2] = static_cast<uint8_t>(h);
    (*out)[i * 2 + 1] = static_cast<uint8_t>(h >> 8);
  }
  return Status::ok_status();
}

uint64_t fnv1a(const std::vector<uint8_t>& bytes) {
  uint64_t h = 1469598103934665603ull;
  for (uint8_t b : bytes) h = (h ^ b) * 1099511628211ull;
  return h;
}

class Writer {
 public:
  Writer(const Graph& graph, WeightStorage storage, EmitStats* stats)
      : graph_(graph), storage_(storage), stats_(*stats), fbb_(1 << 20) {
    if (storage_ == WeightStorage::kFloat16) schema_version_ = kSchemaVersionHalfWeights;
  }

  Status build(const std::string& producer, std::vector<uint8_t>* file) {
    EGP_RETURN_IF_ERROR(assign_tensors());
    std::vector<flatbuffers::Offset<fb::Op>> ops;
    for (int n = 0; n < graph_.node_count(); ++n) {
      if (graph_.node(n).dead) continue;
      flatbuffers::Offset<fb::Op> op;
      EGP_RETURN_IF_ERROR(build_op(n, &op));
      ops.push_back(op);
    }
    std::vector<flatbuffers::Offset<fb::Tensor>> tensors;
    EGP_RETURN_IF_ERROR(build_tensors(&tensors));
    std::vector<flatbuffers::Offset<fb::Buffer>> buffers;
    for (const BufferSlot& b : buffers_) {
      buffers.push_back(fb::CreateBuffer(fbb_, b.offset, b.bytes.size(), buffer_dtype()));
    }
    std::vector<int32_t> inputs, outputs;
    for (ValueId v : graph_.inputs) inputs.push_back(tensor_index_.at(v));
    for (ValueId v : graph_.outputs) outputs.push_back(tensor_index_.at(v));
    const auto model = fb::CreateModel(fbb_, schema_version_, fbb_.CreateString(producer), fbb_.CreateVector(tensors),
                                       fbb_.CreateVector(buffers), fbb_.CreateVector(ops), fbb_.CreateVector(inputs),
                                       fbb_.CreateVector(outputs));
    fb::FinishModelBuffer(fbb_, model);

    FileHeader header;
    header.schema_version = schema_version_;
    header.graph_offset = kFileHeaderSize;
    header.graph_size = fbb_.GetSize();
    header.weights_offset = align_up(header.graph_offset + header.graph_size, kWeightsAlignment);
    header.weights_size = weights_end_;
    file->assign(header.weights_offset + header.weights_size, 0);
    encode_file_header(header, file->data());
    std::memcpy(file->data() + header.graph_offset, fbb_.GetBufferPointer(), fbb_.GetSize());
    for (const BufferSlot& b : buffers_) {
      // An empty buffer's data() may be null, which memcpy must not see even for 0 bytes.
      if (!b.bytes.empty()) std::memcpy(file->data() + header.weights_offset + b.offset, b.bytes.data(), b.bytes.size());
    }
    flatbuffers::Verifier verifier(file->data() + header.graph_offset, header.graph_size);
    if (!fb::VerifyModelBuffer(verifier)) return internal_error("the emitted flatbuffer does not verify");
    stats_.graph_bytes = header.graph_size;
    stats_.weights_bytes = header.weights_size;
    stats_.tensor_count = static_cast<int>(tensor_order_.size());
    stats_.buffer_count = static_cast<int>(buffers_.size());
    return Status::ok_status();
  }

 private:
  struct BufferSlot {
    std::vector<uint8_t> bytes;
    uint64_t offset;
  };

  void add_tensor(ValueId v) {
    if (v == kNoValue || tensor_index_.count(v)) return;
    tensor_index_[v] = static_cast<int32_t>(tensor_order_.size());
    tensor_order_.push_back(v);
  }

  Status assign_tensors() {
    for (ValueId v : graph_.inputs) add_tensor(v);
    for (int n = 0; n < graph_.node_count(); ++n) {
      const Node& node = graph_.node(n);
      if (node.dead) continue;
      for (ValueId in : node.inputs) {
        if (in == kNoValue || graph_.value(in).is_constant()) continue;
        if (!tensor_index_.count(in) && assembled_from_views(in)) add_tensor(in);
        if (!tensor_index_.count(in)) {
          return internal_error("input " + graph_.describe_value(in) + " is used before it is produced");
        }
      }
      for (ValueId out : node.outputs) add_tensor(out);
    }
    for (ValueId v : graph_.outputs) add_tensor(v);
    for (ValueId v : tensor_order_) {
      if (graph_.value(v).view_of != kNoValue) add_tensor(graph_.value(v).view_of);
    }
    return Status::ok_status();
  }

  // A view base read by an op: indexed once all its views are (the loader checks the same).
  bool assembled_from_views(ValueId base) const {
    bool any = false;
    for (ValueId v : tensor_order_) any |= graph_.value(v).view_of == base;
    return any;
  }

  Status int_shape(const Shape& s, std::vector<int32_t>* out) {
    out->clear();
    for (int64_t d : s) {
      if (d < 0 || d > std::numeric_limits<int32_t>::max()) return unsupported("dimension " + std::to_string(d) + " does not fit int32");
      out->push_back(static_cast<int32_t>(d));
    }
    return Status::ok_status();
  }

  Status build_tensors(std::vector<flatbuffers::Offset<fb::Tensor>>* tensors) {
    for (ValueId id : tensor_order_) {
      const Value& v = graph_.value(id);
      if (v.is_constant()) return unsupported("constant " + graph_.describe_value(id) + " used as an activation");
      if (v.type != ElemType::kFloat32) return unsupported("non-float activation " + graph_.describe_value(id));
      std::vector<int32_t> shape, onnx_shape;
      EGP_RETURN_IF_ERROR(int_shape(v.shape, &shape));
      const bool io = graph_.is_graph_input(id) || graph_.is_graph_output(id);
      if (io) EGP_RETURN_IF_ERROR(int_shape(v.onnx_shape.empty() ? v.shape : v.onnx_shape, &onnx_shape));
      const int32_t view_of = v.view_of == kNoValue ? -1 : tensor_index_.at(v.view_of);
      tensors->push_back(fb::CreateTensor(fbb_, fbb_.CreateString(v.name), fbb_.CreateVector(shape), fb::DataType::FLOAT32,
                                          v.flat ? fb::Layout::FLAT : fb::Layout::NHWC,
                                          io ? fbb_.CreateVector(onnx_shape) : 0, view_of, v.view_offset));
    }
    return Status::ok_status();
  }

  fb::DataType buffer_dtype() const {
    return storage_ == WeightStorage::kFloat16 ? fb::DataType::FLOAT16 : fb::DataType::FLOAT32;
  }

  // Buffer index for a constant, reusing an identical one (the heads share weights across levels).
  Status buffer_for(ValueId id, int32_t* index_out) {
    auto cached = buffer_of_value_.find(id);
    if (cached != buffer_of_value_.end()) {
      ++stats_.deduplicated_buffers;
      *index_out = cached->second;
      return Status::ok_status();
    }
    std::vector<uint8_t> bytes;
    if (storage_ == WeightStorage::kFloat16) {
      EGP_RETURN_IF_ERROR(half_bytes(graph_.value(id).data->floats, "weights " + graph_.describe_value(id), &bytes));
    } else {
      bytes = float_bytes(graph_.value(id).data->floats);
    }
    const uint64_t hash = fnv1a(bytes);
    for (int32_t candidate : by_hash_[hash]) {
      if (buffers_[candidate].bytes == bytes) {
        ++stats_.deduplicated_buffers;
        buffer_of_value_[id] = candidate;
        *index_out = candidate;
        return Status::ok_status();
      }
    }
    const int32_t index = static_cast<int32_t>(buffers_.size());
    const uint64_t offset = align_up(weights_end_, kWeightsAlignment);
    weights_end_ = align_up(offset + bytes.size(), kWeightsAlignment);
    buffers_.push_back({std::move(bytes), offset});
    by_hash_[hash].push_back(index);
    buffer_of_value_[id] = index;
    *index_out = index;
    return Status::ok_status();
  }

  Status build_op(int n, flatbuffers::Offset<fb::Op>* op) {
    const Node& node = graph_.node(n);
    if (node.domain != Domain::kEgp) {
      return unsupported("ONNX op " + node.op_type + " has no egp equivalent after optimization: " + graph_.describe_node(n));
    }
    std::vector<int32_t> inputs, outputs;
    for (ValueId out : node.outputs) outputs.push_back(tensor_index_.at(out));
    const fb::Activation act = static_cast<fb::Activation>(node.activation());
    const std::vector<int64_t> k = node.attr_ints("kernel", {0, 0});
    const std::vector<int64_t> s = node.attr_ints("strides", {1, 1});
    const std::vector<int64_t> p = node.attr_ints("pads", {0, 0, 0, 0});
    auto i32 = [](int64_t v) { return static_cast<int32_t>(v); };
    fb::OpParams type;
    flatbuffers::Offset<void> params;
    const std::string& t = node.op_type;
    if (node.is_egp_conv()) {
      inputs.push_back(tensor_index_.at(node.inputs[0]));
      int32_t weights = -1, bias = -1;
      EGP_RETURN_IF_ERROR(buffer_for(node.inputs[1], &weights));
      if (node.inputs.size() > 2 && node.inputs[2] != kNoValue) EGP_RETURN_IF_ERROR(buffer_for(node.inputs[2], &bias));
      if (t == egp_op::kConv2D) {
        type = fb::OpParams::Conv2D;
        params = fb::CreateConv2D(fbb_, i32(k[0]), i32(k[1]), i32(s[0]), i32(s[1]), i32(p[0]), i32(p[1]), i32(p[2]), i32(p[3]),
                                  i32(node.attr_int("groups", 1)), weights, bias, act)
                     .Union();
      } else {
        type = fb::OpParams::DepthwiseConv2D;
        const int64_t multiplier = node.attr_int("multiplier", 1);
        params = fb::CreateDepthwiseConv2D(fbb_, i32(k[0]), i32(k[1]), i32(s[0]), i32(s[1]), i32(p[0]), i32(p[1]), i32(p[2]),
                                           i32(p[3]), weights, bias, act, i32(multiplier))
                     .Union();
        if (multiplier != 1) schema_version_ = std::max(schema_version_, kSchemaVersionDepthwiseMultiplier);
      }
    } else {
      for (ValueId in : node.inputs) {
        if (graph_.value(in).is_constant()) {
          return internal_error("constant input " + graph_.describe_value(in) + " on " + graph_.describe_node(n));
        }
        inputs.push_back(tensor_index_.at(in));
      }
      if (t == egp_op::kMaxPool2D) {
        type = fb::OpParams::MaxPool2D;
        params = fb::CreateMaxPool2D(fbb_, i32(k[0]), i32(k[1]), i32(s[0]), i32(s[1]), i32(p[0]), i32(p[1]), i32(p[2]), i32(p[3]),
                                     static_cast<fb::PadValue>(node.attr_int("pad_value", 0)))
                     .Union();
      } else if (t == egp_op::kGlobalAveragePool) {
        type = fb::OpParams::GlobalAveragePool;
        params = fb::CreateGlobalAveragePool(fbb_).Union();
      } else if (t == egp_op::kAdd) {
        type = fb::OpParams::Add;
        params = fb::CreateAdd(fbb_, act).Union();
      } else if (t == egp_op::kMul) {
        type = fb::OpParams::Mul;
        params = fb::CreateMul(fbb_).Union();
      } else if (t == egp_op::kSigmoid) {
        type = fb::OpParams::Sigmoid;
        params = fb::CreateSigmoid(fbb_).Union();
      } else if (t == egp_op::kSwish) {
        type = fb::OpParams::Swish;
        params = fb::CreateSwish(fbb_).Union();
      } else if (t == egp_op::kUpsample) {
        type = fb::OpParams::Upsample;
        params = fb::CreateUpsample(fbb_, i32(node.attr_int("scale", 2))).Union();
      } else if (t == egp_op::kWeightedSum) {
        std::vector<fb::FuseInput> transforms;
        for (int64_t v : node.attr_ints("transforms")) transforms.push_back(static_cast<fb::FuseInput>(v));
        type = fb::OpParams::WeightedSum;
        params = fb::CreateWeightedSum(fbb_, fbb_.CreateVector(node.attr_floats("weights")), fbb_.CreateVector(transforms), act)
                     .Union();
      } else if (t == egp_op::kCopy) {
        type = fb::OpParams::Copy;
        params = build_copy(node);
        schema_version_ = std::max(schema_version_, kSchemaVersionCopy);
      } else {
        return internal_error("unknown egp op " + graph_.describe_node(n));
      }
    }
    *op = fb::CreateOp(fbb_, type, params, fbb_.CreateVector(inputs), fbb_.CreateVector(outputs), fbb_.CreateString(node.name));
    return Status::ok_status();
  }

  flatbuffers::Offset<void> build_copy(const Node& node) {
    std::vector<flatbuffers::Offset<fb::CopyPiece>> pieces;
    for (const CopyPieceAttr& p : decode_copy_pieces(node.attr_ints("pieces"))) {
      const std::vector<int32_t> dims(p.dims.begin(), p.dims.end());
      pieces.push_back(fb::CreateCopyPiece(fbb_, static_cast<int32_t>(p.input), fbb_.CreateVector(dims), p.src_offset,
                                           fbb_.CreateVector(p.src_strides), p.dst_offset, fbb_.CreateVector(p.dst_strides)));
    }
    return fb::CreateCopy(fbb_, fbb_.CreateVector(pieces)).Union();
  }

  const Graph& graph_;
  WeightStorage storage_;
  // The lowest version that has every op used (older runtimes keep reading older files).
  uint32_t schema_version_ = kSchemaVersionBase;
  EmitStats& stats_;
  flatbuffers::FlatBufferBuilder fbb_;
  std::map<ValueId, int32_t> tensor_index_;
  std::vector<ValueId> tensor_order_;
  std::vector<BufferSlot> buffers_;
  std::unordered_map<uint64_t, std::vector<int32_t>> by_hash_;
  std::map<ValueId, int32_t> buffer_of_value_;
  uint64_t weights_end_ = 0;
};

}  // namespace

Status build_egp_file(const Graph& graph, const std::string& producer, WeightStorage storage, std::vector<uint8_t>* file,
                      EmitStats* stats) {
  if (!graph.nhwc) return internal_error("build_egp_file needs the NHWC graph (run convert_to_nhwc)");
  *stats = EmitStats();
  EGP_RETURN_IF_ERROR(Writer(graph, storage, stats).build(producer, file));
  // One gate: the converter never emits what the runtime's loader would reject.
  std::unique_ptr<Model> loaded;
  const Status load = Model::load_buffer(file->data(), file->size(), &loaded);
  if (!load.ok()) {
    file->clear();
    return Status(load.code(), "the converted graph fails the runtime's load checks, nothing written: " + load.message());
  }
  return Status::ok_status();
}

}  // namespace egp::convert

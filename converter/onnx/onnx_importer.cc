#include "converter/onnx/onnx_importer.h"

#include <cmath>
#include <cstring>
#include <unordered_map>
#include <utility>

#include "base/read_file.h"
#include "converter/onnx/shape_inference.h"
#include "onnx/onnx_pb.h"

namespace egp::convert {
namespace {

constexpr int64_t kMinOpset = 9;
constexpr int64_t kMaxOpset = 17;

// protobuf cannot parse a message above 2 GiB, so a larger file is refused before it is read.
constexpr size_t kMaxOnnxFileBytes = (size_t{1} << 31) - 1;

Status read_file(const std::string& path, std::string* bytes) {
  std::vector<uint8_t> data;
  EGP_RETURN_IF_ERROR(read_regular_file(path, kMaxOnnxFileBytes, "ONNX file", &data));
  bytes->assign(data.begin(), data.end());
  return Status::ok_status();
}

Status convert_data_type(int onnx_type, ElemType* type) {
  switch (onnx_type) {
    case onnx::TensorProto_DataType_FLOAT: *type = ElemType::kFloat32; return Status::ok_status();
    case onnx::TensorProto_DataType_INT64: *type = ElemType::kInt64; return Status::ok_status();
    case onnx::TensorProto_DataType_INT32: *type = ElemType::kInt32; return Status::ok_status();
    case onnx::TensorProto_DataType_BOOL: *type = ElemType::kBool; return Status::ok_status();
    default: return unsupported("tensor data type " + std::to_string(onnx_type) + " (only float32/int64/int32/bool)");
  }
}

// TensorProto -> TensorData, from raw_data (little-endian) or the typed repeated fields.
Status convert_tensor(const onnx::TensorProto& proto, TensorData* out) {
  const std::string what = "tensor '" + proto.name() + "'";
  if (proto.data_location() == onnx::TensorProto_DataLocation_EXTERNAL) {
    return unsupported(what + " uses external data; export the model as a single file");
  }
  Status s = convert_data_type(proto.data_type(), &out->type);
  if (!s.ok()) return unsupported(what + ": " + s.message());
  out->dims.assign(proto.dims().begin(), proto.dims().end());
  for (int64_t d : out->dims) {
    if (d < 0) return invalid_model(what + " has a negative dimension");
  }
  const int64_t n = out->numel();
  if (n < 0 || n > kMaxElements) return invalid_model(what + " has an invalid or huge shape");
  const bool is_float = out->type == ElemType::kFloat32;
  const size_t elem = out->type == ElemType::kInt64 ? 8 : out->type == ElemType::kBool ? 1 : 4;
  // Sizes are checked before anything is allocated: the dims may come from a corrupt file.
  if (proto.has_raw_data() && proto.raw_data().size() != static_cast<size_t>(n) * elem) {
    return invalid_model(what + " holds " + std::to_string(proto.raw_data().size()) + " bytes, expected " +
                         std::to_string(static_cast<size_t>(n) * elem) + " (truncated file?)");
  }
  int64_t stored = is_float ? proto.float_data_size()
                   : out->type == ElemType::kInt64 ? proto.int64_data_size()
                                                    : proto.int32_data_size();
  if (!proto.has_raw_data() && stored != n) {
    return invalid_model(what + " holds " + std::to_string(stored) + " values, expected " + std::to_string(n));
  }
  if (is_float) {
    out->floats.resize(n);
  } else {
    out->ints.resize(n);
  }
  if (proto.has_raw_data()) {
    const std::string& raw = proto.raw_data();
    const auto* bytes = reinterpret_cast<const unsigned char*>(raw.data());
    for (int64_t i = 0; i < n; ++i) {
      uint64_t bits = 0;
      for (size_t b = 0; b < elem; ++b) bits |= static_cast<uint64_t>(bytes[i * elem + b]) << (8 * b);
      switch (out->type) {
        case ElemType::kFloat32: {
          uint32_t u = static_cast<uint32_t>(bits);
          std::memcpy(&out->floats[i], &u, 4);
          break;
        }
        case ElemType::kInt64: out->ints[i] = static_cast<int64_t>(bits); break;
        case ElemType::kInt32: out->ints[i] = static_cast<int32_t>(static_cast<uint32_t>(bits)); break;
        case ElemType::kBool: out->ints[i] = bits != 0; break;
      }
    }
    return Status::ok_status();
  }
  for (int64_t i = 0; i < n; ++i) {
    if (is_float) {
      out->floats[i] = proto.float_data(static_cast<int>(i));
    } else if (out->type == ElemType::kInt64) {
      out->ints[i] = proto.int64_data(static_cast<int>(i));
    } else {
      out->ints[i] = proto.int32_data(static_cast<int>(i));
    }
  }
  return Status::ok_status();
}

Status convert_attribute(const onnx::AttributeProto& proto, const std::string& node_desc, Attribute* out) {
  switch (proto.type()) {
    case onnx::AttributeProto_AttributeType_INT:
      out->kind = Attribute::Kind::kInt;
      out->i = proto.i();
      return Status::ok_status();
    case onnx::AttributeProto_AttributeType_FLOAT:
      out->kind = Attribute::Kind::kFloat;
      out->f = proto.f();
      return Status::ok_status();
    case onnx::AttributeProto_AttributeType_INTS:
      out->kind = Attribute::Kind::kInts;
      out->ints.assign(proto.ints().begin(), proto.ints().end());
      return Status::ok_status();
    case onnx::AttributeProto_AttributeType_FLOATS:
      out->kind = Attribute::Kind::kFloats;
      out->floats.assign(proto.floats().begin(), proto.floats().end());
      return Status::ok_status();
    case onnx::AttributeProto_AttributeType_STRING:
      out->kind = Attribute::Kind::kString;
      out->s = proto.s();
      return Status::ok_status();
    case onnx::AttributeProto_AttributeType_TENSOR: {
      TensorData t;
      EGP_RETURN_IF_ERROR(convert_tensor(proto.t(), &t));
      out->kind = Attribute::Kind::kTensor;
      out->t = std::make_shared<const TensorData>(std::move(t));
      return Status::ok_status();
    }
    default:
      return unsupported("unsupported attribute '" + proto.name() + "' (type " + std::to_string(proto.type()) +
                         ") on " + node_desc);
  }
}

// Constant-13 allows value_float(s)/value_int(s); everything becomes a "value" tensor.
Status normalize_constant(Node* node, const std::string& node_desc) {
  if (node->attrs.size() != 1) return unsupported("Constant with attributes other than one value: " + node_desc);
  auto [key, attr] = *node->attrs.begin();
  TensorData t;
  if (key == "value") return Status::ok_status();
  if (key == "value_float") {
    t = TensorData::from_floats({}, {attr.f});
  } else if (key == "value_floats") {
    t = TensorData::from_floats({static_cast<int64_t>(attr.floats.size())}, attr.floats);
  } else if (key == "value_int") {
    t = TensorData::from_ints({}, {attr.i});
  } else if (key == "value_ints") {
    t = TensorData::from_ints({static_cast<int64_t>(attr.ints.size())}, attr.ints);
  } else {
    return unsupported("unsupported attribute '" + key + "' on " + node_desc);
  }
  node->attrs.clear();
  Attribute value;
  value.kind = Attribute::Kind::kTensor;
  value.t = std::make_shared<const TensorData>(std::move(t));
  node->attrs["value"] = std::move(value);
  return Status::ok_status();
}

// A NaN or Inf weight poisons every output downstream, and the runtime's loader refuses one:
// the converter says so first, naming the initializer the exporter wrote it into.
Status check_finite(const std::string& name, const TensorData& t) {
  for (size_t i = 0; i < t.floats.size(); ++i)
    if (!std::isfinite(t.floats[i]))
      return invalid_model("initializer '" + name + "': element " + std::to_string(i) + " is " +
                           (std::isnan(t.floats[i]) ? "NaN" : t.floats[i] > 0 ? "+Inf" : "-Inf") +
                           " (weights must be finite; check the checkpoint)");
  return Status::ok_status();
}

class Importer {
 public:
  Importer(const ImportOptions& options, Graph* graph, ImportInfo* info)
      : options_(options), graph_(*graph), info_(*info) {}

  Status run(const onnx::ModelProto& model) {
    EGP_RETURN_IF_ERROR(read_opset(model));
    info_.producer = model.producer_name() + (model.producer_version().empty() ? "" : " " + model.producer_version());
    const onnx::GraphProto& g = model.graph();
    if (g.sparse_initializer_size() > 0) return unsupported("sparse initializers");
    for (const onnx::TensorProto& init : g.initializer()) {
      TensorData t;
      EGP_RETURN_IF_ERROR(convert_tensor(init, &t));
      EGP_RETURN_IF_ERROR(check_finite(init.name(), t));
      if (by_name_.count(init.name())) return invalid_model("initializer '" + init.name() + "' defined twice");
      by_name_[init.name()] = graph_.add_constant(init.name(), std::move(t));
    }
    EGP_RETURN_IF_ERROR(read_inputs(g));
    for (int i = 0; i < g.node_size(); ++i) EGP_RETURN_IF_ERROR(read_node(g.node(i), i));
    info_.node_count = g.node_size();
    if (g.output_size() == 0) return invalid_model("the graph has no outputs");
    for (const onnx::ValueInfoProto& out : g.output()) {
      auto it = by_name_.find(out.name());
      if (it == by_name_.end()) return invalid_model("graph output '" + out.name() + "' is never produced");
      graph_.outputs.push_back(it->second);
    }
    EGP_RETURN_IF_ERROR(graph_.sort_topologically());
    return infer_graph(graph_);
  }

 private:
  Status read_opset(const onnx::ModelProto& model) {
    int64_t opset = -1;
    for (const onnx::OperatorSetIdProto& id : model.opset_import()) {
      if (id.domain().empty() || id.domain() == "ai.onnx") opset = id.version();
    }
    if (opset < 0) return invalid_model("no default-domain opset_import");
    if (opset < kMinOpset || opset > kMaxOpset) {
      return unsupported("opset " + std::to_string(opset) + " (supported: " + std::to_string(kMinOpset) + ".." +
                         std::to_string(kMaxOpset) + ")");
    }
    graph_.opset = opset;
    info_.opset = opset;
    return Status::ok_status();
  }

  Status read_inputs(const onnx::GraphProto& g) {
    for (const onnx::ValueInfoProto& in : g.input()) {
      if (by_name_.count(in.name())) continue;  // IR < 4 lists initializers as inputs too
      if (!graph_.inputs.empty()) return unsupported("more than one graph input ('" + in.name() + "')");
      Value v;
      v.name = in.name();
      if (!in.type().has_tensor_type()) return unsupported("graph input '" + in.name() + "' is not a tensor");
      const onnx::TypeProto_Tensor& tt = in.type().tensor_type();
      if (tt.elem_type() != onnx::TensorProto_DataType_FLOAT) {
        return unsupported("graph input '" + in.name() + "' has data type " + std::to_string(tt.elem_type()) +
                           " (only float32)");
      }
      if (!tt.has_shape()) return invalid_argument("graph input '" + in.name() + "' has an unknown shape; export with a fixed input size");
      std::string dims_text = "[";
      bool dynamic = false;
      for (int d = 0; d < tt.shape().dim_size(); ++d) {
        const onnx::TensorShapeProto_Dimension& dim = tt.shape().dim(d);
        if (d) dims_text += ',';
        if (dim.has_dim_value() && dim.dim_value() > 0) {
          v.shape.push_back(dim.dim_value());
          dims_text += std::to_string(dim.dim_value());
        } else {
          dynamic = true;
          dims_text += dim.has_dim_param() ? dim.dim_param() : "?";
        }
      }
      dims_text += "]";
      if (dynamic) {
        return invalid_argument("graph input '" + in.name() + "' has a dynamic shape " + dims_text +
                                "; export with a fixed input size (no dynamic_axes)");
      }
      if (v.shape.size() != 4 || v.shape[0] != 1 || v.shape[1] != 3) {
        return invalid_argument("graph input '" + in.name() + "' has shape " + dims_text + ", expected [1,3,S,S]");
      }
      const int64_t m = options_.input_size_multiple;
      if (m > 1 && (v.shape[2] % m != 0 || v.shape[3] % m != 0)) {
        return invalid_argument("input size " + std::to_string(v.shape[2]) + "x" + std::to_string(v.shape[3]) +
                                " is not a multiple of " + std::to_string(m) +
                                " (the P7 stride; BiFPN resampling would not line up)");
      }
      v.has_shape = true;
      ValueId id = graph_.add_value(std::move(v));
      by_name_[in.name()] = id;
      graph_.inputs.push_back(id);
    }
    if (graph_.inputs.empty()) return invalid_model("the graph has no input");
    return Status::ok_status();
  }

  ValueId value_for(const std::string& name) {
    auto it = by_name_.find(name);
    if (it != by_name_.end()) return it->second;
    Value v;
    v.name = name;
    ValueId id = graph_.add_value(std::move(v));
    by_name_[name] = id;
    return id;
  }

  Status read_node(const onnx::NodeProto& proto, int position) {
    Node node;
    node.op_type = proto.op_type();
    node.name = proto.name().empty() ? proto.op_type() + "_" + std::to_string(position) : proto.name();
    ++info_.op_counts[node.op_type];
    std::string desc = "node '" + node.name + "' (" + node.op_type + ")";
    if (!proto.domain().empty() && proto.domain() != "ai.onnx") {
      return unsupported("ONNX op " + proto.domain() + "::" + node.op_type + " is not supported: " + desc);
    }
    for (const std::string& in : proto.input()) node.inputs.push_back(in.empty() ? kNoValue : value_for(in));
    // Trailing omitted optionals ("") carry no meaning; dropping them keeps input counts simple.
    while (!node.inputs.empty() && node.inputs.back() == kNoValue) node.inputs.pop_back();
    for (const std::string& out : proto.output()) {
      if (out.empty()) {
        node.outputs.push_back(kNoValue);
        continue;
      }
      ValueId id = value_for(out);
      if (graph_.value(id).is_constant() || graph_.is_graph_input(id) || defined_.count(out)) {
        return invalid_model("value '" + out + "' is defined twice (by " + desc + ")");
      }
      defined_[out] = true;
      node.outputs.push_back(id);
    }
    for (const onnx::AttributeProto& a : proto.attribute()) {
      Attribute attr;
      EGP_RETURN_IF_ERROR(convert_attribute(a, desc, &attr));
      node.attrs[a.name()] = std::move(attr);
    }
    if (node.op_type == "Constant") EGP_RETURN_IF_ERROR(normalize_constant(&node, desc));
    graph_.add_node(std::move(node));
    return Status::ok_status();
  }

  const ImportOptions& options_;
  Graph& graph_;
  ImportInfo& info_;
  std::unordered_map<std::string, ValueId> by_name_;
  std::unordered_map<std::string, bool> defined_;
};

}  // namespace

Status import_onnx_bytes(const std::string& bytes, const ImportOptions& options, Graph* graph, ImportInfo* info) {
  if (bytes.empty()) return invalid_model("empty file");
  onnx::ModelProto model;
  if (!model.ParseFromString(bytes)) {
    return invalid_model("not an ONNX model: the protobuf does not parse (truncated or not ONNX)");
  }
  if (model.ir_version() <= 0 || !model.has_graph() || model.graph().node_size() == 0) {
    return invalid_model("not an ONNX model: no ir_version or no graph (truncated or not ONNX)");
  }
  *graph = Graph();
  *info = ImportInfo();
  return Importer(options, graph, info).run(model);
}

Status import_onnx_file(const std::string& path, const ImportOptions& options, Graph* graph, ImportInfo* info) {
  std::string bytes;
  EGP_RETURN_IF_ERROR(read_file(path, &bytes));
  Status s = import_onnx_bytes(bytes, options, graph, info);
  if (!s.ok()) return Status(s.code(), "'" + path + "': " + s.message());
  return s;
}

}  // namespace egp::convert

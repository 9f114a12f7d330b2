// The converter's own graph IR: values (static shapes, optional constant data) and nodes (ONNX ops
// as imported, egp ops as the passes produce them). Nodes are kept in topological order; passes
// mark nodes dead or append new ones and the pipeline re-sorts between passes.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "base/status.h"
#include "converter/ir/tensor_data.h"

namespace egp::convert {

using ValueId = int32_t;
inline constexpr ValueId kNoValue = -1;  // an omitted optional input

struct Value {
  std::string name;
  ElemType type = ElemType::kFloat32;
  Shape shape;
  bool has_shape = false;
  std::shared_ptr<const TensorData> data;  // non-null for constants
  // Set by head_output_views: this value occupies elements [view_offset, +numel) of view_of.
  ValueId view_of = kNoValue;
  int64_t view_offset = 0;
  bool flat = false;  // egp Layout FLAT (a non-image output such as [1,N,K])
  Shape onnx_shape;   // the ONNX (NCHW) shape, recorded for graph inputs/outputs

  bool is_constant() const { return data != nullptr; }
};

struct Attribute {
  enum class Kind { kInt, kFloat, kInts, kFloats, kString, kTensor };
  Kind kind = Kind::kInt;
  int64_t i = 0;
  float f = 0.0f;
  std::vector<int64_t> ints;
  std::vector<float> floats;
  std::string s;
  std::shared_ptr<const TensorData> t;
};

enum class Domain { kOnnx, kEgp };

// egp op types, spelled as in the schema's OpParams union.
namespace egp_op {
inline constexpr const char* kConv2D = "Conv2D";
// int attribute "multiplier" (default 1): outputs per input channel, stored blocked (egp.fbs).
inline constexpr const char* kDepthwiseConv2D = "DepthwiseConv2D";
inline constexpr const char* kMaxPool2D = "MaxPool2D";
inline constexpr const char* kGlobalAveragePool = "GlobalAveragePool";
inline constexpr const char* kAdd = "Add";
inline constexpr const char* kMul = "Mul";
inline constexpr const char* kSigmoid = "Sigmoid";
inline constexpr const char* kSwish = "Swish";
inline constexpr const char* kUpsample = "Upsample";
inline constexpr const char* kWeightedSum = "WeightedSum";
inline constexpr const char* kCopy = "Copy";
}  // namespace egp_op

// Mirrors egp.fbs Activation; stored as the int attribute "activation" on egp ops.
enum class Activation : int64_t { kNone = 0, kRelu = 1, kSigmoid = 2, kSwish = 3 };
const char* activation_name(Activation a);

// Mirrors egp.fbs FuseInput; stored in the ints attribute "transforms" of WeightedSum.
enum class FuseInput : int64_t { kIdentity = 0, kUpsample2x = 1, kMaxPool3x3s2 = 2 };

// Mirrors egp.fbs PadValue; the int attribute "pad_value" of MaxPool2D.
enum class PadValue : int64_t { kZero = 0, kNegInf = 1 };

// One block of an egp Copy (egp.fbs CopyPiece), as stored in the ints attribute "pieces":
// [input, rank, src_offset, dst_offset, dims..., src_strides..., dst_strides...] per piece.
struct CopyPieceAttr {
  int64_t input = 0;
  Shape dims;
  int64_t src_offset = 0;
  std::vector<int64_t> src_strides;
  int64_t dst_offset = 0;
  std::vector<int64_t> dst_strides;
};
void encode_copy_piece(int64_t input, const Shape& dims, int64_t src_offset, const std::vector<int64_t>& src_strides,
                       int64_t dst_offset, const std::vector<int64_t>& dst_strides, std::vector<int64_t>* encoded);
std::vector<CopyPieceAttr> decode_copy_pieces(const std::vector<int64_t>& encoded);

struct Node {
  std::string name;
  std::string op_type;
  Domain domain = Domain::kOnnx;
  std::vector<ValueId> inputs;  // kNoValue for an omitted optional input
  std::vector<ValueId> outputs;
  std::map<std::string, Attribute> attrs;
  bool dead = false;

  bool is_onnx(const char* type) const { return domain == Domain::kOnnx && op_type == type; }
  bool is_egp(const char* type) const { return domain == Domain::kEgp && op_type == type; }
  bool is_egp_conv() const { return is_egp(egp_op::kConv2D) || is_egp(egp_op::kDepthwiseConv2D); }
  // "Conv" or "egp.Conv2D"
  std::string qualified_type() const;

  bool has_attr(const std::string& key) const { return attrs.count(key) != 0; }
  int64_t attr_int(const std::string& key, int64_t fallback) const;
  float attr_float(const std::string& key, float fallback) const;
  std::vector<int64_t> attr_ints(const std::string& key, std::vector<int64_t> fallback = {}) const;
  std::vector<float> attr_floats(const std::string& key) const;
  std::string attr_string(const std::string& key, const std::string& fallback) const;
  void set_int(const std::string& key, int64_t v);
  void set_float(const std::string& key, float v);
  void set_ints(const std::string& key, std::vector<int64_t> v);
  void set_floats(const std::string& key, std::vector<float> v);

  Activation activation() const { return static_cast<Activation>(attr_int("activation", 0)); }
  void set_activation(Activation a) { set_int("activation", static_cast<int64_t>(a)); }
};

class Graph {
 public:
  int64_t opset = 0;
  bool nhwc = false;  // set by convert_to_nhwc: 4-D shapes are NHWC, weights OHWI
  std::vector<ValueId> inputs;
  std::vector<ValueId> outputs;
  // How each head output is produced (fast head path or general data movement), for --dump.
  std::map<ValueId, std::string> output_paths;

  // Values.
  ValueId add_value(Value v);
  ValueId add_constant(const std::string& name_hint, TensorData data);
  const Value& value(ValueId id) const { return values_[id]; }
  Value& mutable_value(ValueId id) { return values_[id]; }
  int value_count() const { return static_cast<int>(values_.size()); }
  // A name no other value uses, derived from hint.
  std::string unique_value_name(const std::string& hint);

  // Nodes. Indices are stable until sort_topologically().
  int node_count() const { return static_cast<int>(nodes_.size()); }
  const Node& node(int index) const { return nodes_[index]; }
  Node& mutable_node(int index);  // invalidates the use index
  int add_node(Node n);           // appended at the end
  void kill_node(int index);

  // Use/def queries over live nodes.
  int producer(ValueId id) const;              // node index, -1 for inputs/constants
  const std::vector<int>& consumers(ValueId id) const;  // live node indices (with repeats)
  bool is_graph_output(ValueId id) const;
  bool is_graph_input(ValueId id) const;
  // True when the value feeds nothing but `node_index` (and is not a graph output).
  bool only_used_by(ValueId id, int node_index) const;
  // Rewires every live use of `from` (node inputs and graph outputs) to `to`.
  void replace_uses(ValueId from, ValueId to);

  // Drops dead nodes and orders the rest topologically, keeping the current order where it is
  // already valid. Fails on cycles and on inputs that nothing defines.
  Status sort_topologically();

  // "node 'name' (Conv, inputs: x [1,3,256,256], w [8,3,3,3] const)"
  std::string describe_node(int index) const;
  std::string describe_value(ValueId id) const;

 private:
  void rebuild_index() const;

  std::vector<Value> values_;
  std::vector<Node> nodes_;
  std::set<std::string> value_names_;
  mutable bool index_dirty_ = true;
  mutable std::vector<int> producer_;
  mutable std::vector<std::vector<int>> consumers_;
};

}  // namespace egp::convert

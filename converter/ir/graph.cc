#include "converter/ir/graph.h"

#include <algorithm>
#include <queue>
#include <utility>

namespace egp::convert {

const char* activation_name(Activation a) {
  switch (a) {
    case Activation::kNone: return "NONE";
    case Activation::kRelu: return "RELU";
    case Activation::kSigmoid: return "SIGMOID";
    case Activation::kSwish: return "SWISH";
  }
  return "?";
}

std::string Node::qualified_type() const {
  return domain == Domain::kEgp ? "egp." + op_type : op_type;
}

int64_t Node::attr_int(const std::string& key, int64_t fallback) const {
  auto it = attrs.find(key);
  return it != attrs.end() && it->second.kind == Attribute::Kind::kInt ? it->second.i : fallback;
}

float Node::attr_float(const std::string& key, float fallback) const {
  auto it = attrs.find(key);
  return it != attrs.end() && it->second.kind == Attribute::Kind::kFloat ? it->second.f : fallback;
}

std::vector<int64_t> Node::attr_ints(const std::string& key, std::vector<int64_t> fallback) const {
  auto it = attrs.find(key);
  return it != attrs.end() && it->second.kind == Attribute::Kind::kInts ? it->second.ints : fallback;
}

std::vector<float> Node::attr_floats(const std::string& key) const {
  auto it = attrs.find(key);
  return it != attrs.end() && it->second.kind == Attribute::Kind::kFloats ? it->second.floats
                                                                           : std::vector<float>{};
}

std::string Node::attr_string(const std::string& key, const std::string& fallback) const {
  auto it = attrs.find(key);
  return it != attrs.end() && it->second.kind == Attribute::Kind::kString ? it->second.s : fallback;
}

void Node::set_int(const std::string& key, int64_t v) {
  Attribute a;
  a.kind = Attribute::Kind::kInt;
  a.i = v;
  attrs[key] = std::move(a);
}

void Node::set_float(const std::string& key, float v) {
  Attribute a;
  a.kind = Attribute::Kind::kFloat;
  a.f = v;
  attrs[key] = std::move(a);
}

void Node::set_ints(const std::string& key, std::vector<int64_t> v) {
  Attribute a;
  a.kind = Attribute::Kind::kInts;
  a.ints = std::move(v);
  attrs[key] = std::move(a);
}

void Node::set_floats(const std::string& key, std::vector<float> v) {
  Attribute a;
  a.kind = Attribute::Kind::kFloats;
  a.floats = std::move(v);
  attrs[key] = std::move(a);
}

void encode_copy_piece(int64_t input, const Shape& dims, int64_t src_offset, const std::vector<int64_t>& src_strides,
                       int64_t dst_offset, const std::vector<int64_t>& dst_strides, std::vector<int64_t>* encoded) {
  encoded->insert(encoded->end(), {input, static_cast<int64_t>(dims.size()), src_offset, dst_offset});
  encoded->insert(encoded->end(), dims.begin(), dims.end());
  encoded->insert(encoded->end(), src_strides.begin(), src_strides.end());
  encoded->insert(encoded->end(), dst_strides.begin(), dst_strides.end());
}

std::vector<CopyPieceAttr> decode_copy_pieces(const std::vector<int64_t>& e) {
  std::vector<CopyPieceAttr> pieces;
  size_t at = 0;
  while (at + 4 <= e.size()) {
    CopyPieceAttr p;
    p.input = e[at];
    const size_t rank = static_cast<size_t>(e[at + 1]);
    p.src_offset = e[at + 2];
    p.dst_offset = e[at + 3];
    at += 4;
    if (at + 3 * rank > e.size()) break;
    p.dims.assign(e.begin() + at, e.begin() + at + rank);
    p.src_strides.assign(e.begin() + at + rank, e.begin() + at + 2 * rank);
    p.dst_strides.assign(e.begin() + at + 2 * rank, e.begin() + at + 3 * rank);
    at += 3 * rank;
    pieces.push_back(std::move(p));
  }
  return pieces;
}

ValueId Graph::add_value(Value v) {
  value_names_.insert(v.name);
  values_.push_back(std::move(v));
  index_dirty_ = true;
  return static_cast<ValueId>(values_.size() - 1);
}

ValueId Graph::add_constant(const std::string& name_hint, TensorData data) {
  Value v;
  v.name = unique_value_name(name_hint);
  v.type = data.type;
  v.shape = data.dims;
  v.has_shape = true;
  v.data = std::make_shared<const TensorData>(std::move(data));
  return add_value(std::move(v));
}

std::string Graph::unique_value_name(const std::string& hint) {
  if (!value_names_.count(hint)) return hint;
  for (int i = 1;; ++i) {
    std::string candidate = hint + "_" + std::to_string(i);
    if (!value_names_.count(candidate)) return candidate;
  }
}

Node& Graph::mutable_node(int index) {
  index_dirty_ = true;
  return nodes_[index];
}

int Graph::add_node(Node n) {
  nodes_.push_back(std::move(n));
  index_dirty_ = true;
  return static_cast<int>(nodes_.size() - 1);
}

void Graph::kill_node(int index) {
  nodes_[index].dead = true;
  index_dirty_ = true;
}

void Graph::rebuild_index() const {
  // Rebuilt after every rewrite that passes query again, so reuse the lists' storage.
  producer_.assign(values_.size(), -1);
  for (std::vector<int>& uses : consumers_) uses.clear();
  consumers_.resize(values_.size());
  for (int n = 0; n < node_count(); ++n) {
    const Node& node = nodes_[n];
    if (node.dead) continue;
    for (ValueId out : node.outputs) {
      if (out != kNoValue) producer_[out] = n;
    }
    for (ValueId in : node.inputs) {
      if (in != kNoValue) consumers_[in].push_back(n);
    }
  }
  index_dirty_ = false;
}

int Graph::producer(ValueId id) const {
  if (index_dirty_) rebuild_index();
  return producer_[id];
}

const std::vector<int>& Graph::consumers(ValueId id) const {
  if (index_dirty_) rebuild_index();
  return consumers_[id];
}

bool Graph::is_graph_output(ValueId id) const {
  return std::find(outputs.begin(), outputs.end(), id) != outputs.end();
}

bool Graph::is_graph_input(ValueId id) const {
  return std::find(inputs.begin(), inputs.end(), id) != inputs.end();
}

bool Graph::only_used_by(ValueId id, int node_index) const {
  if (is_graph_output(id)) return false;
  const std::vector<int>& uses = consumers(id);
  if (uses.empty()) return false;
  return std::all_of(uses.begin(), uses.end(), [&](int n) { return n == node_index; });
}

void Graph::replace_uses(ValueId from, ValueId to) {
  for (Node& node : nodes_) {
    if (node.dead) continue;
    for (ValueId& in : node.inputs) {
      if (in == from) in = to;
    }
  }
  for (ValueId& out : outputs) {
    if (out == from) out = to;
  }
  index_dirty_ = true;
}

Status Graph::sort_topologically() {
  std::vector<Node> live;
  live.reserve(nodes_.size());
  for (Node& node : nodes_) {
    if (!node.dead) live.push_back(std::move(node));
  }
  // Kahn's algorithm; the ready queue is ordered by the current position so an already sorted
  // graph keeps its order exactly.
  std::vector<int> producer(values_.size(), -1);
  for (int n = 0; n < static_cast<int>(live.size()); ++n) {
    for (ValueId out : live[n].outputs) {
      if (out == kNoValue) continue;
      if (producer[out] != -1) {
        return invalid_model("value '" + values_[out].name + "' is produced by two nodes ('" +
                             live[producer[out]].name + "' and '" + live[n].name + "')");
      }
      producer[out] = n;
    }
  }
  // A value assembled from views is produced by the producers of its views.
  std::vector<std::vector<int>> view_producers(values_.size());
  for (size_t v = 0; v < values_.size(); ++v) {
    if (values_[v].view_of != kNoValue && producer[v] != -1) view_producers[values_[v].view_of].push_back(producer[v]);
  }
  std::vector<int> pending(live.size(), 0);
  std::vector<std::vector<int>> users(live.size());
  for (int n = 0; n < static_cast<int>(live.size()); ++n) {
    for (ValueId in : live[n].inputs) {
      if (in == kNoValue) continue;
      const Value& v = values_[in];
      int p = producer[in];
      if (p == -1 && !view_producers[in].empty()) {
        for (int vp : view_producers[in]) {
          ++pending[n];
          users[vp].push_back(n);
        }
        continue;
      }
      if (p == -1) {
        if (!v.is_constant() && !is_graph_input(in)) {
          return invalid_model("input '" + v.name + "' of node '" + live[n].name +
                               "' is not produced by any node, initializer or graph input");
        }
        continue;
      }
      ++pending[n];
      users[p].push_back(n);
    }
  }
  std::priority_queue<int, std::vector<int>, std::greater<int>> ready;
  for (int n = 0; n < static_cast<int>(live.size()); ++n) {
    if (pending[n] == 0) ready.push(n);
  }
  std::vector<Node> sorted;
  sorted.reserve(live.size());
  while (!ready.empty()) {
    int n = ready.top();
    ready.pop();
    for (int u : users[n]) {
      if (--pending[u] == 0) ready.push(u);
    }
    sorted.push_back(std::move(live[n]));
  }
  if (sorted.size() != live.size()) return invalid_model("the graph has a cycle");
  nodes_ = std::move(sorted);
  index_dirty_ = true;
  return Status::ok_status();
}

std::string Graph::describe_value(ValueId id) const {
  if (id == kNoValue) return "<none>";
  const Value& v = values_[id];
  std::string s = "'" + v.name + "' ";
  s += v.has_shape ? shape_to_string(v.shape) : "[?]";
  if (v.type != ElemType::kFloat32) s += std::string(" ") + elem_type_name(v.type);
  if (v.is_constant()) s += " const";
  return s;
}

std::string Graph::describe_node(int index) const {
  const Node& node = nodes_[index];
  std::string s = "node '" + node.name + "' (" + node.qualified_type() + ", inputs: ";
  if (node.inputs.empty()) s += "none";
  for (size_t i = 0; i < node.inputs.size(); ++i) {
    if (i) s += ", ";
    s += describe_value(node.inputs[i]);
  }
  return s + ")";
}

}  // namespace egp::convert

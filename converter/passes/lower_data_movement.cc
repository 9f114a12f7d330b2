// General data movement. Every ONNX layout op left after the fast head paths -- Identity, Cast
// (float to float), Reshape, Flatten, Squeeze, Unsqueeze, Transpose, Slice, Gather (constant
// indices), Expand, Concat, Split -- becomes a strided window on a stored value (strided_view.h);
// windows compose, so a chain costs nothing until something must read it. Where a window must
// be stored (read by a compute op, a graph output, a Concat):
//   - it is the stored bytes already: the consumer reads the base, or the base's producer writes
//     straight into the value (the base becomes a view of it);
//   - a Concat whose inputs land in contiguous slices: each input's producer writes its slice
//     (a view), or a copy fills it;
//   - otherwise one egp Copy (runtime/ops/copy_op.cc) moves the elements.
// Values are stored as convert_to_nhwc will lay them out: 4-D activations NHWC, the rest
// row-major (stored_strides), so the windows are computed on the final bytes.
#include <algorithm>
#include <map>
#include <set>
#include <string>

#include "converter/onnx/op_helpers.h"
#include "converter/passes/passes.h"
#include "converter/passes/strided_view.h"

namespace egp::convert {
namespace {

bool is_movement(const Node& n) {
  static const std::set<std::string> kOps = {"Identity", "Cast",  "Reshape", "Flatten", "Squeeze", "Unsqueeze",
                                             "Transpose", "Slice", "Gather",  "Expand",  "Concat",  "Split"};
  return n.domain == Domain::kOnnx && kOps.count(n.op_type) != 0;
}

struct Piece {
  StridedView src;
  int64_t dst_offset = 0;
  std::vector<int64_t> dst_strides;
};

class Lowering {
 public:
  explicit Lowering(Graph& graph) : g_(graph) {
    for (ValueId v = 0; v < g_.value_count(); ++v) {
      if (g_.value(v).view_of != kNoValue) view_bases_.insert(g_.value(v).view_of);
    }
  }

  Status run() {
    for (int n = 0; n < g_.node_count(); ++n) {
      const Node& node = g_.node(n);
      if (node.dead || !is_movement(node)) continue;
      bool handled = false;
      EGP_RETURN_IF_ERROR(lower(n, &handled));
      if (handled) g_.kill_node(n);
    }
    std::vector<ValueId> values;
    for (const auto& entry : pending_) values.push_back(entry.first);
    for (ValueId v : values) {  // looked up each time: rebase() retargets the windows
      if (g_.is_graph_output(v) || !g_.consumers(v).empty()) store(v, pending_.at(v));
    }
    return Status::ok_status();
  }

 private:
  StridedView view_of(ValueId v) const {
    auto it = pending_.find(v);
    return it != pending_.end() ? it->second : whole_value(g_, v);
  }

  // Leaves nodes it cannot lower in place (check_lowered then names them).
  Status lower(int n, bool* handled) {
    const Node node = g_.node(n);  // a copy: new values and nodes grow the graph's tables
    for (ValueId out : node.outputs) {
      if (out != kNoValue && g_.value(out).type != ElemType::kFloat32) return Status::ok_status();
    }
    const size_t data_inputs = node.op_type == "Concat" ? node.inputs.size() : 1;
    for (size_t i = 0; i < data_inputs; ++i) {
      if (node.inputs[i] == kNoValue || g_.value(node.inputs[i]).type != ElemType::kFloat32) return Status::ok_status();
      if (g_.value(node.inputs[i]).is_constant()) {
        return unsupported("data movement of a constant together with activations: " + g_.describe_node(n));
      }
    }
    const ValueId out = node.outputs[0];
    const Shape out_shape = g_.value(out).shape;  // copied: new values grow the table
    for (ValueId o : node.outputs) {
      if (o != kNoValue && shape_numel(g_.value(o).shape) == 0) return unsupported("empty tensor from " + g_.describe_node(n));
    }
    const std::string& op = node.op_type;
    const StridedView in = view_of(node.inputs[0]);
    name_[out] = node.name;
    if (op == "Identity" || op == "Cast") {
      if (op == "Cast" && node.attr_int("to", 1) != 1) return Status::ok_status();
      pending_[out] = in;
    } else if (op == "Reshape" || op == "Flatten" || op == "Squeeze" || op == "Unsqueeze") {
      StridedView r;
      if (!reshape_view(in, out_shape, &r)) {
        // Not one window: store the input row-major first, which any reshape can read.
        const ValueId temp = add_value(g_.value(node.inputs[0]).name + "_contiguous", in.shape, /*flat=*/true);
        add_copy(node.name, temp, {{in, 0, stored_strides(g_.value(temp))}});
        reshape_view(whole_value(g_, temp), out_shape, &r);
      }
      pending_[out] = r;
    } else if (op == "Transpose") {
      pending_[out] = transpose_view(in, node.attr_ints("perm"));
    } else if (op == "Slice") {
      SliceRange range;
      EGP_RETURN_IF_ERROR(resolve_slice(g_, n, &range));
      pending_[out] = sliced(node.inputs[0], in, range.start, range.step, range.count);
    } else if (op == "Expand") {
      pending_[out] = expand_view(in, out_shape);
    } else if (op == "Gather") {
      return lower_gather(n, node, in, handled);
    } else if (op == "Split") {
      return lower_split(n, node, in, handled);
    } else if (op == "Concat") {
      lower_concat(node);
    }
    *handled = true;
    return Status::ok_status();
  }

  Status lower_gather(int n, const Node& node, const StridedView& in, bool* handled) {
    const TensorData* indices = constant_input(g_, node, 1);
    if (!indices || !is_integer(indices->type)) return Status::ok_status();  // dynamic: check_lowered rejects it
    int64_t axis;
    if (!normalize_axis(node.attr_int("axis", 0), static_cast<int64_t>(in.shape.size()), &axis)) {
      return invalid_model("Gather axis out of range on " + g_.describe_node(n));
    }
    const int64_t dim = in.shape[axis];
    std::vector<int64_t> idx;
    for (int64_t i = 0; i < indices->numel(); ++i) {
      int64_t k = indices->as_int(i);
      if (k < 0) k += dim;
      if (k < 0 || k >= dim) return invalid_model("Gather index out of range on " + g_.describe_node(n));
      idx.push_back(k);
    }
    const ValueId out = node.outputs[0];
    *handled = true;
    if (indices->dims.empty()) {
      pending_[out] = select_view(in, axis, idx[0]);
      return Status::ok_status();
    }
    const int64_t step = idx.size() > 1 ? idx[1] - idx[0] : 1;
    bool progression = indices->dims.size() == 1 && step != 0;
    for (size_t i = 1; i < idx.size() && progression; ++i) progression = idx[i] - idx[i - 1] == step;
    if (progression) {
      std::vector<int64_t> start(in.shape.size(), 0), steps(in.shape.size(), 1);
      Shape count = in.shape;
      start[axis] = idx[0];
      steps[axis] = step;
      count[axis] = static_cast<int64_t>(idx.size());
      pending_[out] = slice_view(in, start, steps, count);
      return Status::ok_status();
    }
    // Any other index set: one piece per index, stored into the output.
    const std::vector<int64_t> t = stored_strides(g_.value(out));
    const size_t idx_rank = indices->dims.size();
    std::vector<int64_t> dst_strides(t.begin(), t.begin() + axis);
    dst_strides.insert(dst_strides.end(), t.begin() + axis + static_cast<int64_t>(idx_rank), t.end());
    const std::vector<int64_t> idx_strides = strides_of(indices->dims);
    std::vector<Piece> pieces;
    for (size_t j = 0; j < idx.size(); ++j) {
      int64_t dst = 0;
      for (size_t k = 0; k < idx_rank; ++k) dst += (static_cast<int64_t>(j) / idx_strides[k] % indices->dims[k]) * t[axis + k];
      pieces.push_back({select_view(in, axis, idx[j]), dst, dst_strides});
    }
    add_copy(node.name, out, pieces);
    note_output(out, "general path: Copy (gather)");
    return Status::ok_status();
  }

  Status lower_split(int n, const Node& node, const StridedView& in, bool* handled) {
    int64_t axis;
    if (!normalize_axis(node.attr_int("axis", 0), static_cast<int64_t>(in.shape.size()), &axis)) {
      return invalid_model("Split axis out of range on " + g_.describe_node(n));
    }
    int64_t begin = 0;
    for (ValueId o : node.outputs) {
      if (o == kNoValue) continue;
      const Shape& s = g_.value(o).shape;
      if (s.size() != in.shape.size()) return invalid_model("Split output rank on " + g_.describe_node(n));
      std::vector<int64_t> start(in.shape.size(), 0), steps(in.shape.size(), 1);
      start[axis] = begin;
      pending_[o] = sliced(node.inputs[0], in, start, steps, s);
      name_[o] = node.name;
      begin += s[axis];
    }
    if (begin > in.shape[axis]) return invalid_model("Split sizes exceed the input on " + g_.describe_node(n));
    *handled = true;
    return Status::ok_status();
  }

  // A slice of a Concat output that lies within one of its inputs reads that input (so a tensor
  // joined and cut apart again costs nothing; the Concat may then be dead code).
  StridedView sliced(ValueId value, const StridedView& view, const std::vector<int64_t>& start,
                     const std::vector<int64_t>& step, const Shape& count) const {
    auto it = concat_parts_.find(value);
    if (it != concat_parts_.end()) {
      const int64_t axis = it->second.axis;
      bool plain = true;
      for (size_t d = 0; d < view.shape.size(); ++d) {
        plain &= step[d] == 1 && (static_cast<int64_t>(d) == axis || (start[d] == 0 && count[d] == view.shape[d]));
      }
      for (const auto& [begin, part] : it->second.parts) {
        if (!plain || start[axis] < begin || start[axis] + count[axis] > begin + part.shape[axis]) continue;
        std::vector<int64_t> local = start;
        local[axis] -= begin;
        return slice_view(part, local, step, count);
      }
    }
    return slice_view(view, start, step, count);
  }

  // Each input's slice of the output; as views of the output where every slice is contiguous.
  void lower_concat(const Node& node) {
    const ValueId out = node.outputs[0];
    Value& value = g_.mutable_value(out);
    if (value.shape.size() != 4) value.flat = true;  // egp Layout FLAT, like the fast head path
    const std::vector<int64_t> t = stored_strides(g_.value(out));
    int64_t axis = 0;
    normalize_axis(node.attr_int("axis", 0), static_cast<int64_t>(t.size()), &axis);
    std::vector<Piece> pieces;
    bool contiguous = can_be_view_base(out);
    int64_t at = 0;
    ConcatParts& record = concat_parts_[out];
    record.axis = axis;
    for (ValueId in : node.inputs) {
      const StridedView v = view_of(in);
      record.parts.emplace_back(at, v);
      pieces.push_back({v, at * t[axis], t});
      contiguous &= is_contiguous(v.shape, t);
      at += v.shape[axis];
    }
    std::vector<bool> as_view(pieces.size(), false);
    int views = 0;
    std::set<ValueId> used;
    for (size_t i = 0; i < pieces.size() && contiguous; ++i) {
      const StridedView& v = pieces[i].src;
      as_view[i] = is_stored_order(g_, v, t) && can_become_view(v.base) && used.insert(v.base).second;
      views += as_view[i];
    }
    if (views == 0) {
      add_copy(node.name, out, pieces);
      note_output(out, "general path: Copy (concat of " + std::to_string(pieces.size()) + ")");
      return;
    }
    for (size_t i = 0; i < pieces.size(); ++i) {
      if (as_view[i]) {
        make_view(pieces[i].src.base, out, pieces[i].dst_offset);
        continue;
      }
      const ValueId slot = add_value(g_.value(out).name + "_part" + std::to_string(i), {shape_numel(pieces[i].src.shape)}, true);
      g_.mutable_value(slot).view_of = out;
      g_.mutable_value(slot).view_offset = pieces[i].dst_offset;
      add_copy(node.name, slot, {{pieces[i].src, 0, t}});
    }
    view_bases_.insert(out);
    note_output(out, "general path: " + std::to_string(views) + " producers write views, " +
                         std::to_string(pieces.size() - views) + " Copy");
  }

  // A value read by a compute op or returned: alias when the window is the stored bytes.
  void store(ValueId v, const StridedView& view) {
    Value& value = g_.mutable_value(v);
    if (value.shape.size() != 4 && g_.is_graph_output(v)) value.flat = true;
    const std::vector<int64_t> t = stored_strides(g_.value(v));
    if (is_stored_order(g_, view, t)) {
      const Value& base = g_.value(view.base);
      if (!g_.is_graph_output(v) && base.shape == g_.value(v).shape && stored_strides(base) == t) {
        g_.replace_uses(v, view.base);
        return;
      }
      if (can_become_view(view.base) && can_be_view_base(v)) {
        make_view(view.base, v, 0);
        view_bases_.insert(v);
        note_output(v, "general path: the producer writes the output (a view)");
        return;
      }
      if (rebase(view.base, v)) return;
    }
    add_copy(name_.count(v) ? name_[v] : g_.value(v).name, v, {{view, 0, t}});
    note_output(v, "general path: Copy");
  }

  // A value assembled from views whose bytes are exactly v's: its views become v's (same
  // offsets) and everything reading it reads v. Only when no reader depends on its shape.
  bool rebase(ValueId base, ValueId v) {
    if (!view_bases_.count(base) || g_.is_graph_output(base) || g_.is_graph_input(base) || !can_be_view_base(v) ||
        view_bases_.count(v) || g_.producer(v) >= 0) {
      return false;
    }
    for (int reader : g_.consumers(base)) {
      if (!g_.node(reader).is_egp(egp_op::kCopy) && g_.value(base).shape != g_.value(v).shape) return false;
    }
    for (ValueId w = 0; w < g_.value_count(); ++w) {
      if (g_.value(w).view_of == base) g_.mutable_value(w).view_of = v;
    }
    for (auto& entry : pending_) {
      if (entry.second.base == base) entry.second.base = v;
    }
    g_.replace_uses(base, v);
    view_bases_.erase(base);
    view_bases_.insert(v);
    g_.output_paths.erase(base);
    note_output(v, "general path: producers write views of the output");
    return true;
  }

  bool is_contiguous(const Shape& dims, const std::vector<int64_t>& strides) const {
    std::vector<std::pair<int64_t, int64_t>> axes;  // (stride, size) of the non-trivial axes
    for (size_t d = 0; d < dims.size(); ++d) {
      if (dims[d] != 1) axes.emplace_back(strides[d], dims[d]);
    }
    std::sort(axes.begin(), axes.end());
    int64_t expect = 1;
    for (const auto& [stride, size] : axes) {
      if (stride != expect) return false;
      expect *= size;
    }
    return true;
  }

  // The value's producer may write into another value's bytes instead of its own.
  bool can_become_view(ValueId b) const {
    const Value& v = g_.value(b);
    return !v.is_constant() && !g_.is_graph_input(b) && !g_.is_graph_output(b) && v.view_of == kNoValue &&
           !view_bases_.count(b) && g_.producer(b) >= 0;
  }
  bool can_be_view_base(ValueId v) const { return g_.value(v).view_of == kNoValue && !g_.is_graph_input(v); }

  void make_view(ValueId b, ValueId base, int64_t offset) {
    Value& v = g_.mutable_value(b);
    v.view_of = base;
    v.view_offset = offset;
  }

  ValueId add_value(const std::string& hint, Shape shape, bool flat) {
    Value v;
    v.name = g_.unique_value_name(hint);
    v.shape = std::move(shape);
    v.has_shape = true;
    v.flat = flat;
    return g_.add_value(std::move(v));
  }

  void add_copy(const std::string& name, ValueId out, const std::vector<Piece>& pieces) {
    Node copy;
    copy.name = name;
    copy.op_type = egp_op::kCopy;
    copy.domain = Domain::kEgp;
    copy.outputs = {out};
    std::vector<int64_t> encoded;
    for (const Piece& p : pieces) {
      auto it = std::find(copy.inputs.begin(), copy.inputs.end(), p.src.base);
      const int64_t input = it - copy.inputs.begin();
      if (it == copy.inputs.end()) copy.inputs.push_back(p.src.base);
      encode_copy_piece(input, p.src.shape, p.src.offset, p.src.strides, p.dst_offset, p.dst_strides, &encoded);
    }
    copy.set_ints("pieces", std::move(encoded));
    g_.add_node(std::move(copy));
  }

  void note_output(ValueId v, const std::string& path) {
    if (g_.is_graph_output(v)) g_.output_paths[v] = path;
  }

  struct ConcatParts {
    int64_t axis = 0;
    std::vector<std::pair<int64_t, StridedView>> parts;  // (first index on the axis, input)
  };

  Graph& g_;
  std::map<ValueId, ConcatParts> concat_parts_;
  std::map<ValueId, StridedView> pending_;  // movement outputs, not stored (yet)
  std::map<ValueId, std::string> name_;     // the ONNX node each came from
  std::set<ValueId> view_bases_;
};

}  // namespace

Status lower_data_movement(Graph& graph) { return Lowering(graph).run(); }

}  // namespace egp::convert

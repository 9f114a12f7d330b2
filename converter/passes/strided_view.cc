#include "converter/passes/strided_view.h"

namespace egp::convert {

std::vector<int64_t> stored_strides(const Value& v) {
  const Shape& s = v.shape;
  if (s.size() == 4 && !v.flat) {  // [N,C,H,W] stored [N,H,W,C]
    return {s[1] * s[2] * s[3], 1, s[3] * s[1], s[1]};
  }
  std::vector<int64_t> strides(s.size(), 1);
  for (size_t d = s.size(); d-- > 1;) strides[d - 1] = strides[d] * s[d];
  return strides;
}

StridedView whole_value(const Graph& graph, ValueId id) {
  StridedView v;
  v.base = id;
  v.shape = graph.value(id).shape;
  v.strides = stored_strides(graph.value(id));
  return v;
}

bool is_stored_order(const Graph& graph, const StridedView& view, const std::vector<int64_t>& strides) {
  if (view.offset != 0 || shape_numel(view.shape) != shape_numel(graph.value(view.base).shape)) return false;
  for (size_t d = 0; d < view.shape.size(); ++d) {
    if (view.shape[d] != 1 && view.strides[d] != strides[d]) return false;
  }
  return true;
}

bool reshape_view(const StridedView& in, const Shape& shape, StridedView* out) {
  // Size-1 axes carry no stride; the rest is matched in groups of equal element count, and each
  // group of old axes must be one run (outer stride = inner stride * inner size).
  std::vector<int64_t> dims, strides;
  for (size_t d = 0; d < in.shape.size(); ++d) {
    if (in.shape[d] == 1) continue;
    dims.push_back(in.shape[d]);
    strides.push_back(in.strides[d]);
  }
  StridedView r;
  r.base = in.base;
  r.offset = in.offset;
  r.shape = shape;
  r.strides.assign(shape.size(), 0);
  size_t oi = 0, ni = 0;
  while (oi < dims.size() && ni < shape.size()) {
    if (shape[ni] == 1) {
      ++ni;
      continue;
    }
    size_t oj = oi + 1, nj = ni + 1;
    int64_t old_count = dims[oi], new_count = shape[ni];
    while (old_count != new_count) {
      if (new_count < old_count) {
        if (nj >= shape.size()) return false;
        new_count *= shape[nj++];
      } else {
        if (oj >= dims.size()) return false;
        old_count *= dims[oj++];
      }
    }
    for (size_t k = oi; k + 1 < oj; ++k) {
      if (strides[k] != strides[k + 1] * dims[k + 1]) return false;
    }
    r.strides[nj - 1] = strides[oj - 1];
    for (size_t k = nj - 1; k > ni; --k) r.strides[k - 1] = r.strides[k] * shape[k];
    oi = oj;
    ni = nj;
  }
  if (oi != dims.size()) return false;  // element counts differ (shape inference prevents it)
  *out = std::move(r);
  return true;
}

StridedView transpose_view(const StridedView& in, const std::vector<int64_t>& perm) {
  StridedView r = in;
  for (size_t d = 0; d < perm.size(); ++d) {
    r.shape[d] = in.shape[perm[d]];
    r.strides[d] = in.strides[perm[d]];
  }
  return r;
}

StridedView slice_view(const StridedView& in, const std::vector<int64_t>& start, const std::vector<int64_t>& step,
                       const Shape& count) {
  StridedView r = in;
  for (size_t d = 0; d < in.shape.size(); ++d) {
    r.offset += start[d] * in.strides[d];
    r.strides[d] = in.strides[d] * step[d];
    r.shape[d] = count[d];
  }
  return r;
}

StridedView select_view(const StridedView& in, int64_t axis, int64_t index) {
  StridedView r = in;
  r.offset += index * in.strides[axis];
  r.shape.erase(r.shape.begin() + axis);
  r.strides.erase(r.strides.begin() + axis);
  return r;
}

StridedView expand_view(const StridedView& in, const Shape& shape) {
  StridedView r = in;
  r.shape = shape;
  r.strides.assign(shape.size(), 0);
  const size_t lead = shape.size() - in.shape.size();
  for (size_t d = 0; d < in.shape.size(); ++d) {
    if (in.shape[d] == shape[lead + d]) r.strides[lead + d] = in.strides[d];
  }
  return r;
}

}  // namespace egp::convert

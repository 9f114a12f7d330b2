#include "converter/ir/tensor_data.h"

#include <cmath>
#include <limits>
#include <utility>

namespace egp::convert {

const char* elem_type_name(ElemType type) {
  switch (type) {
    case ElemType::kFloat32: return "float32";
    case ElemType::kInt64: return "int64";
    case ElemType::kInt32: return "int32";
    case ElemType::kBool: return "bool";
  }
  return "?";
}

bool is_integer(ElemType type) { return type != ElemType::kFloat32; }

int64_t shape_numel(const Shape& shape) {
  // Saturates instead of overflowing: a corrupt model can declare absurd dimensions, and the
  // callers reject anything above kMaxElements anyway.
  int64_t n = 1;
  for (int64_t d : shape) {
    if (d < 0) return -1;
    if (__builtin_mul_overflow(n, d, &n)) return std::numeric_limits<int64_t>::max();
  }
  return n;
}

std::string shape_to_string(const Shape& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(shape[i]);
  }
  return s + "]";
}

double TensorData::as_double(int64_t i) const {
  return type == ElemType::kFloat32 ? static_cast<double>(floats[i]) : static_cast<double>(ints[i]);
}

int64_t saturating_int(double v) {
  if (std::isnan(v)) return 0;
  if (v >= 9.2e18) return std::numeric_limits<int64_t>::max();
  if (v <= -9.2e18) return std::numeric_limits<int64_t>::min();
  return static_cast<int64_t>(v);
}

int64_t TensorData::as_int(int64_t i) const {
  // Float shape values only occur in Resize/Upsample scales; truncation matches ONNX's floor.
  return type == ElemType::kFloat32 ? saturating_int(std::floor(floats[i])) : ints[i];
}

TensorData TensorData::from_floats(Shape dims, std::vector<float> values) {
  TensorData t;
  t.type = ElemType::kFloat32;
  t.dims = std::move(dims);
  t.floats = std::move(values);
  return t;
}

TensorData TensorData::from_ints(Shape dims, std::vector<int64_t> values, ElemType type) {
  TensorData t;
  t.type = type;
  t.dims = std::move(dims);
  t.ints = std::move(values);
  return t;
}

}  // namespace egp::convert

// Constant tensor contents inside the converter IR: initializers, Constant nodes and everything
// constant folding computes from them. Floats and integers are stored separately so int64 shape
// arithmetic stays exact.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace egp::convert {

// Element types the converter understands. kBool and kInt32 are stored in `ints`.
enum class ElemType { kFloat32, kInt64, kInt32, kBool };

const char* elem_type_name(ElemType type);
bool is_integer(ElemType type);

using Shape = std::vector<int64_t>;

// Product of the dimensions (1 for a scalar); -1 if a dimension is negative, saturating at
// INT64_MAX on overflow.
int64_t shape_numel(const Shape& shape);

// Largest tensor the converter accepts (elements); bounds what a corrupt file can make it allocate.
inline constexpr int64_t kMaxElements = int64_t{1} << 31;
// "[1,3,256,256]"
std::string shape_to_string(const Shape& shape);

// double -> int64 without undefined behaviour for NaN or out-of-range values (from corrupt files).
int64_t saturating_int(double v);

struct TensorData {
  ElemType type = ElemType::kFloat32;
  Shape dims;
  std::vector<float> floats;  // kFloat32
  std::vector<int64_t> ints;  // kInt64, kInt32, kBool

  int64_t numel() const { return shape_numel(dims); }
  // Element i as double / int64 regardless of the storage; used by shape arithmetic.
  double as_double(int64_t i) const;
  int64_t as_int(int64_t i) const;

  static TensorData from_floats(Shape dims, std::vector<float> values);
  static TensorData from_ints(Shape dims, std::vector<int64_t> values, ElemType type = ElemType::kInt64);
};

}  // namespace egp::convert

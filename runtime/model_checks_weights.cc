// Weight values: finite in either storage. A NaN or Inf weight shifts every output downstream
// (one NaN in the seeded model moved outputs by 97 % of their range and still "detected" a
// drill), and neither the converter nor PyTorch ever writes one on purpose.
#include <cstring>

#include "base/half_float.h"
#include "runtime/model_checks.h"

namespace egp::checks {
namespace {

std::string hex(uint32_t v, int digits) {
  const char* hex_digits = "0123456789abcdef";
  std::string s(static_cast<size_t>(digits), '0');
  for (int i = 0; i < digits; ++i) s[static_cast<size_t>(digits - 1 - i)] = hex_digits[(v >> (4 * i)) & 0xf];
  return s;
}

}  // namespace

std::string non_finite_weight(const fb::Buffer& b, const uint8_t* weights_segment) {
  const uint8_t* p = weights_segment + b.offset();
  if (b.dtype() == fb::DataType::FLOAT16) {
    for (uint64_t i = 0; i < b.size() / 2; ++i) {
      const uint16_t h = load_half_le(p + 2 * i);
      if (!half_bits_finite(h))
        return "FLOAT16 element " + std::to_string(i) + " is " + (h & 0x3ffu ? "NaN" : "Inf") + " (bits 0x" + hex(h, 4) + ")";
    }
    return "";
  }
  for (uint64_t i = 0; i < b.size() / 4; ++i) {
    uint32_t bits;  // the file is little-endian, as is every CPU this runs on
    std::memcpy(&bits, p + 4 * i, sizeof bits);
    if ((bits & 0x7f800000u) == 0x7f800000u)
      return "FLOAT32 element " + std::to_string(i) + " is " + (bits & 0x7fffffu ? "NaN" : "Inf") + " (bits 0x" +
             hex(bits, 8) + ")";
  }
  return "";
}

std::string dtype_name(fb::DataType t) {
  const char* name = fb::EnumNameDataType(t);  // "" when out of range
  return *name ? name : "number " + std::to_string(static_cast<int>(t)) + " (unknown)";
}

}  // namespace egp::checks

// IEEE 754 binary16 ("half") encoding, the storage of fp16 weight buffers. Portable bit
// arithmetic, so the converter (x86) and the runtime (any CPU) produce and read the same bits.
#pragma once

#include <cstdint>
#include <cstring>

namespace egp {

inline constexpr float kHalfMax = 65504.0f;

// Round to nearest, ties to even (what F16C and the ARM FCVT instructions do by default).
// NaN stays NaN (quiet), values that round past kHalfMax become +-Inf.
inline uint16_t float_to_half_bits(float f) {
  uint32_t x;
  std::memcpy(&x, &f, sizeof x);
  const uint16_t sign = static_cast<uint16_t>((x >> 16) & 0x8000u);
  const uint32_t abs = x & 0x7fffffffu;
  if (abs >= 0x7f800000u) return static_cast<uint16_t>(sign | (abs > 0x7f800000u ? 0x7e00u : 0x7c00u));
  if (abs >= 0x477ff000u) return static_cast<uint16_t>(sign | 0x7c00u);  // >= 65520 rounds to Inf
  if (abs >= 0x38800000u) {  // normal half: rebias the exponent (127 -> 15), keep 10 mantissa bits
    const uint32_t t = abs - 0x38000000u;
    uint32_t h = t >> 13;
    const uint32_t rest = t & 0x1fffu;
    if (rest > 0x1000u || (rest == 0x1000u && (h & 1u))) ++h;  // a carry into the exponent is right
    return static_cast<uint16_t>(sign | h);
  }
  // Subnormal half (units of 2^-24) or zero.
  const int exponent = static_cast<int>(abs >> 23);
  if (exponent < 102) return sign;  // below 2^-25: rounds to zero
  const uint32_t mantissa = (abs & 0x7fffffu) | 0x800000u;
  const int shift = 126 - exponent;  // 14..24
  uint32_t h = mantissa >> shift;
  const uint32_t rest = mantissa & ((1u << shift) - 1u), halfway = 1u << (shift - 1);
  if (rest > halfway || (rest == halfway && (h & 1u))) ++h;  // may become the smallest normal: fine
  return static_cast<uint16_t>(sign | h);
}

// Exact: every half is a float.
inline float half_bits_to_float(uint16_t h) {
  const uint32_t sign = static_cast<uint32_t>(h & 0x8000u) << 16;
  const uint32_t exponent = (h >> 10) & 0x1fu, mantissa = h & 0x3ffu;
  uint32_t bits;
  if (exponent == 0x1f) {
    bits = sign | 0x7f800000u | (mantissa << 13);
  } else if (exponent != 0) {
    bits = sign | ((exponent + 112u) << 23) | (mantissa << 13);
  } else {
    const float v = static_cast<float>(mantissa) * 5.9604644775390625e-8f;  // mantissa * 2^-24
    std::memcpy(&bits, &v, sizeof bits);
    bits |= sign;
  }
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

// Inf and NaN have an all-ones exponent.
inline bool half_bits_finite(uint16_t h) { return (h & 0x7c00u) != 0x7c00u; }

// Little-endian half at `p` (weights segments are little-endian, like every field of the file).
inline uint16_t load_half_le(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }

}  // namespace egp

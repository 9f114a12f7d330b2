// Element access shared by the float and the fp16 (IEEE half bits, uint16_t) reference twins:
// each ref is written once over an element type, and computes in float or double either way.
#pragma once

#include <cstdint>

#include "base/half_float.h"

namespace egp::kernels {

inline float to_float(float v) { return v; }
inline float to_float(uint16_t h) { return half_bits_to_float(h); }

// Rounds once to the element type (nearest even for halves).
template <typename Element>
Element from_float(float v);
template <>
inline float from_float<float>(float v) { return v; }
template <>
inline uint16_t from_float<uint16_t>(float v) { return float_to_half_bits(v); }

// double -> half goes through float: a double rounding, which can differ from the correctly
// rounded half only on exact float ties of the half grid (measure zero for transcendental results).
template <typename Element>
Element from_double(double v) {
  return from_float<Element>(static_cast<float>(v));
}

}  // namespace egp::kernels

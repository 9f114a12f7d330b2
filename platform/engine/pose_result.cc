#include "platform/engine/pose_result.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace egp {
namespace {

void put_f32_le(float v, uint8_t* out) {
  uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  out[0] = static_cast<uint8_t>(bits);
  out[1] = static_cast<uint8_t>(bits >> 8);
  out[2] = static_cast<uint8_t>(bits >> 16);
  out[3] = static_cast<uint8_t>(bits >> 24);
}

float get_f32_le(const uint8_t* in) {
  const uint32_t bits = static_cast<uint32_t>(in[0]) | (static_cast<uint32_t>(in[1]) << 8) |
                        (static_cast<uint32_t>(in[2]) << 16) | (static_cast<uint32_t>(in[3]) << 24);
  float v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

}  // namespace

std::array<uint8_t, kPoseMessageBytes> encode_pose_message(const PoseResult& r) {
  std::array<uint8_t, kPoseMessageBytes> bytes{};
  if (!r.detected) return bytes;
  // A receiver cannot tell an inf or NaN pose from a real one: such a pose is sent as "nothing".
  for (int i = 0; i < 3; ++i)
    for (double v : {r.rotation[i], r.translation[i]})
      if (!std::isfinite(v) || std::fabs(v) > std::numeric_limits<float>::max()) return bytes;
  for (int i = 0; i < 3; ++i) put_f32_le(static_cast<float>(r.rotation[i]), &bytes[4 * i]);
  for (int i = 0; i < 3; ++i) put_f32_le(static_cast<float>(r.translation[i]), &bytes[12 + 4 * i]);
  return bytes;
}

void decode_pose_message(const uint8_t bytes[kPoseMessageBytes], float values_out[6]) {
  for (int i = 0; i < 6; ++i) values_out[i] = get_f32_le(bytes + 4 * i);
}

}  // namespace egp

#include "apps/egopose/image_file_check.h"

#include <array>
#include <cstring>

namespace egp::cli {
namespace {

uint32_t read_be32(const uint8_t* p) {
  return uint32_t{p[0]} << 24 | uint32_t{p[1]} << 16 | uint32_t{p[2]} << 8 | uint32_t{p[3]};
}

// CRC-32 as PNG defines it (ISO 3309, reflected polynomial 0xedb88320).
uint32_t crc32(const uint8_t* p, size_t n) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xffffffffu;
  for (size_t i = 0; i < n; ++i) c = table[(c ^ p[i]) & 0xff] ^ (c >> 8);
  return c ^ 0xffffffffu;
}

std::string png_problem(const std::vector<uint8_t>& b) {
  size_t at = 8;  // after the signature
  bool first = true;
  while (true) {
    if (b.size() - at < 12) return "it is truncated: it ends at byte " + std::to_string(b.size()) + " without an IEND chunk";
    const uint32_t length = read_be32(&b[at]);
    if (length > b.size() - at - 12)
      return "it is truncated: the chunk at byte " + std::to_string(at) + " needs " + std::to_string(length) +
             " bytes, " + std::to_string(b.size() - at - 12) + " are left";
    const uint8_t* type = &b[at + 4];
    const std::string name(reinterpret_cast<const char*>(type), 4);
    if (first && name != "IHDR") return "it does not start with an IHDR chunk";
    first = false;
    if (crc32(type, length + 4) != read_be32(type + 4 + length))
      return "the CRC of chunk '" + name + "' at byte " + std::to_string(at) + " does not match (the file is corrupt)";
    at += 12 + length;
    if (name == "IEND") return "";
  }
}

std::string jpeg_problem(const std::vector<uint8_t>& b) {
  const std::string truncated = "it is truncated: it ends at byte " + std::to_string(b.size()) + " without an end-of-image marker";
  size_t at = 2;  // after SOI
  while (true) {
    // A marker: 0xff, any fill 0xff bytes, then its code.
    if (at >= b.size()) return truncated;
    if (b[at] != 0xff) return "byte " + std::to_string(at) + " should start a marker (the file is corrupt)";
    while (at < b.size() && b[at] == 0xff) ++at;
    if (at >= b.size()) return truncated;
    const uint8_t code = b[at++];
    if (code == 0xd9) return "";                                // EOI
    if (code == 0x01 || (code >= 0xd0 && code <= 0xd7)) continue;  // TEM, RSTn: no length
    if (code == 0x00 || code == 0xd8) return "a misplaced marker at byte " + std::to_string(at - 2) + " (the file is corrupt)";
    if (b.size() - at < 2) return truncated;
    const size_t length = size_t{b[at]} << 8 | b[at + 1];
    if (length < 2) return "the segment at byte " + std::to_string(at - 2) + " has length " + std::to_string(length);
    if (length > b.size() - at) return truncated;
    at += length;
    if (code != 0xda) continue;
    // After a start-of-scan: entropy-coded data up to the next marker that is not a stuffed
    // 0xff00 or a restart marker.
    while (true) {
      if (b.size() - at < 2) return truncated;
      if (b[at] == 0xff && b[at + 1] != 0x00 && !(b[at + 1] >= 0xd0 && b[at + 1] <= 0xd7) && b[at + 1] != 0xff) break;
      ++at;
    }
  }
}

}  // namespace

std::string image_container_problem(const std::vector<uint8_t>& bytes) {
  static const uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPng, 8) == 0) return png_problem(bytes);
  if (bytes.size() >= 2 && bytes[0] == 0xff && bytes[1] == 0xd8) return jpeg_problem(bytes);
  return "it is neither a PNG nor a JPEG file (no PNG signature, no JPEG start-of-image marker)";
}

}  // namespace egp::cli

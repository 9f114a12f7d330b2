// Whether a PNG or JPEG file is whole, before it is decoded. OpenCV's decoders hand back what
// they could read of a truncated JPEG (libjpeg only warns, and fills the rest with grey), so a
// cut-off frame would be estimated as if it were real. The container is walked instead: every PNG
// chunk with its CRC up to IEND; every JPEG segment and scan up to EOI.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace egp::cli {

// "" when the bytes are a complete PNG or JPEG container, else what is wrong (and where).
std::string image_container_problem(const std::vector<uint8_t>& bytes);

}  // namespace egp::cli

// Reading a whole input file (frame, camera file, .npy, .onnx) safely: only regular files, at
// most a given size. A directory, a FIFO or a device is refused with a message naming it, without
// blocking (the open is non-blocking and the type is checked before any read), and a file is
// never read past max_bytes + 1, so /dev/zero or a huge file cannot exhaust memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "base/status.h"

namespace egp {

// `what` names the file's role in messages ("frame file", "camera file", ...).
Status read_regular_file(const std::string& path, size_t max_bytes, const char* what, std::vector<uint8_t>* out);

// Opens `path` for reading without ever blocking (a FIFO with no writer would block a plain
// open) and checks that it is a regular file. Returns the descriptor in *fd_out, or -1 where the
// platform has no descriptors (then the caller uses its own open; the check is done by stat).
Status open_regular_file(const std::string& path, const char* what, int* fd_out, uint64_t* size_out);

}  // namespace egp

// Writing a whole output file (.egp, .npy, picture) so that its final name only ever holds a
// complete file: the bytes go to a temporary name beside it, are flushed and closed with every
// error checked, and only then renamed over the final name. An interrupted or failed write leaves
// at most the temporary file, never a partial file under the name a reader looks for.
#pragma once

#include <cstddef>
#include <string>

#include "base/status.h"

namespace egp {

// The temporary name a write into `path` goes through (path + ".tmp").
std::string temporary_name_for(const std::string& path);

// Any error (cannot create, disk full, cannot rename) is an I/O error naming the file; the
// temporary file is then removed.
Status write_file_atomically(const std::string& path, const void* data, size_t size);

}  // namespace egp

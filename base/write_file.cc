#include "base/write_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace egp {

std::string temporary_name_for(const std::string& path) { return path + ".tmp"; }

Status write_file_atomically(const std::string& path, const void* data, size_t size) {
  const std::string tmp = temporary_name_for(path);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return io_error("cannot create '" + tmp + "': " + std::strerror(errno));
  errno = 0;
  bool ok = size == 0 || std::fwrite(data, 1, size, f) == size;
  ok = std::fflush(f) == 0 && ok;
  const int write_errno = errno;
  ok = std::fclose(f) == 0 && ok;  // a full disk may show only here
  if (!ok) {
    std::remove(tmp.c_str());
    return io_error("cannot write '" + path + "': " + (write_errno ? std::strerror(write_errno) : "write error"));
  }
  // std::filesystem::rename replaces an existing file on Windows too (std::rename does not).
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    return io_error("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
  }
  return Status();
}

}  // namespace egp

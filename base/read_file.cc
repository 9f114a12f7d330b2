#include "base/read_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

#if defined(__unix__) || defined(__APPLE__)
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#define EGP_HAVE_POSIX_FILES 1
#else
#include <sys/stat.h>
#include <sys/types.h>
#endif

namespace egp {
namespace {

std::string named(const char* what, const std::string& path) { return std::string(what) + " '" + path + "'"; }

// `size` is the size the file system reports, or 0 when it only showed up while reading.
Status too_long(const char* what, const std::string& path, uint64_t size, size_t max_bytes) {
  return invalid_argument(named(what, path) + " has " + (size ? std::to_string(size) : std::string("more than")) +
                          (size ? " bytes, more than the " : " the ") + std::to_string(max_bytes) + " it may have");
}

// Room for the whole file plus one byte, so a file that grew past max_bytes is noticed.
size_t read_budget(uint64_t size, size_t max_bytes) {
  return size < max_bytes ? static_cast<size_t>(size) + 1 : max_bytes + 1;
}

}  // namespace

#if EGP_HAVE_POSIX_FILES
Status open_regular_file(const std::string& path, const char* what, int* fd_out, uint64_t* size_out) {
  *fd_out = -1;
  // O_NONBLOCK: opening a FIFO that has no writer returns at once instead of waiting forever.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return io_error("cannot open " + named(what, path) + ": " + std::strerror(errno));
  struct stat st;
  if (fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    return io_error("cannot stat " + named(what, path) + ": " + std::strerror(err));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    const char* kind = S_ISDIR(st.st_mode) ? "a directory" : S_ISFIFO(st.st_mode) ? "a FIFO" : "not a regular file";
    return io_error(named(what, path) + " is " + kind + " (a regular file is needed)");
  }
  // Back to blocking reads: a regular file never blocks, and plain reads are what callers expect.
  const int flags = fcntl(fd, F_GETFL);
  if (flags >= 0) (void)fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  *fd_out = fd;
  *size_out = static_cast<uint64_t>(st.st_size);
  return Status();
}

Status read_regular_file(const std::string& path, size_t max_bytes, const char* what, std::vector<uint8_t>* out) {
  int fd = -1;
  uint64_t size = 0;
  EGP_RETURN_IF_ERROR(open_regular_file(path, what, &fd, &size));
  if (size > max_bytes) {
    ::close(fd);
    return too_long(what, path, size, max_bytes);
  }
  out->resize(read_budget(size, max_bytes));
  size_t got = 0;
  while (got < out->size()) {
    const ssize_t n = ::read(fd, out->data() + got, out->size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      return io_error("cannot read " + named(what, path) + ": " + std::strerror(err));
    }
    if (n == 0) break;
    got += static_cast<size_t>(n);
  }
  ::close(fd);
  out->resize(got);
  if (got > max_bytes) return too_long(what, path, 0, max_bytes);
  return Status();
}
#else
Status open_regular_file(const std::string& path, const char* what, int* fd_out, uint64_t* size_out) {
  *fd_out = -1;
  struct _stat64 st;
  if (_stat64(path.c_str(), &st) != 0) return io_error("cannot open " + named(what, path) + ": " + std::strerror(errno));
  if ((st.st_mode & _S_IFMT) != _S_IFREG) {
    const char* kind = (st.st_mode & _S_IFMT) == _S_IFDIR ? "a directory" : "not a regular file";
    return io_error(named(what, path) + " is " + kind + " (a regular file is needed)");
  }
  *size_out = static_cast<uint64_t>(st.st_size);
  return Status();
}

Status read_regular_file(const std::string& path, size_t max_bytes, const char* what, std::vector<uint8_t>* out) {
  int fd = -1;
  uint64_t size = 0;
  EGP_RETURN_IF_ERROR(open_regular_file(path, what, &fd, &size));
  if (size > max_bytes) return too_long(what, path, size, max_bytes);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return io_error("cannot open " + named(what, path) + ": " + std::strerror(errno));
  out->resize(read_budget(size, max_bytes));
  const size_t got = std::fread(out->data(), 1, out->size(), f);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) return io_error("cannot read " + named(what, path));
  out->resize(got);
  if (got > max_bytes) return too_long(what, path, 0, max_bytes);
  return Status();
}
#endif

}  // namespace egp

#include "runtime/mapped_file.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <new>

#if defined(__unix__) || defined(__APPLE__)
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#define EGP_HAVE_MMAP 1
#else
#include <cstdio>
#endif

#include "runtime/read_file.h"

namespace egp {

MappedFile::~MappedFile() {
#if EGP_HAVE_MMAP
  if (mapped_) {
    munmap(const_cast<uint8_t*>(data_), size_);
    return;
  }
#endif
  std::free(const_cast<uint8_t*>(data_));
}

Status MappedFile::copy_of(const void* data, size_t size, std::unique_ptr<MappedFile>* out) {
  if (!data && size) return invalid_argument("model buffer is null");
  std::unique_ptr<MappedFile> f(new MappedFile());
  void* block = std::aligned_alloc(64, (size + 63) / 64 * 64 + 64);
  if (!block) return Status(StatusCode::kOutOfMemory, "cannot allocate " + std::to_string(size) + " bytes for the model");
  if (size) std::memcpy(block, data, size);
  f->data_ = static_cast<uint8_t*>(block);
  f->size_ = size;
  *out = std::move(f);
  return Status();
}

#if EGP_HAVE_MMAP
Status MappedFile::open(const std::string& path, std::unique_ptr<MappedFile>* out) {
  // Checked to be a regular file before anything could block (a FIFO without a writer would).
  int fd = -1;
  uint64_t file_size = 0;
  EGP_RETURN_IF_ERROR(open_regular_file(path, "model file", &fd, &file_size));
  const size_t size = static_cast<size_t>(file_size);
  if (size == 0) {
    ::close(fd);
    return invalid_model("'" + path + "' is empty");
  }
  void* p = mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (p == MAP_FAILED) return io_error("cannot map '" + path + "': " + std::strerror(errno));
  std::unique_ptr<MappedFile> f(new MappedFile());
  f->data_ = static_cast<const uint8_t*>(p);
  f->size_ = size;
  f->mapped_ = true;
  *out = std::move(f);
  return Status();
}

void MappedFile::prefetch_range(size_t offset, size_t length) const {
#ifdef MADV_POPULATE_READ
  if (!mapped_ || offset >= size_) return;
  const size_t page = static_cast<size_t>(sysconf(_SC_PAGESIZE));
  const size_t begin = offset / page * page;
  const size_t end = std::min(offset + length, size_);
  madvise(const_cast<uint8_t*>(data_) + begin, end - begin, MADV_POPULATE_READ);  // advisory
#else
  (void)offset;
  (void)length;
#endif
}

void MappedFile::release_range(size_t offset, size_t length) const {
  if (!mapped_ || offset >= size_) return;
  const size_t page = static_cast<size_t>(sysconf(_SC_PAGESIZE));
  const size_t begin = (offset + page - 1) / page * page;  // whole pages inside the range only
  const size_t end = std::min(offset + length, size_) / page * page;
  if (end > begin) madvise(const_cast<uint8_t*>(data_) + begin, end - begin, MADV_DONTNEED);
}
#else
Status MappedFile::open(const std::string& path, std::unique_ptr<MappedFile>* out) {
  std::FILE* fp = std::fopen(path.c_str(), "rb");
  if (!fp) return io_error("cannot open '" + path + "'");
  std::fseek(fp, 0, SEEK_END);
  long size = std::ftell(fp);
  std::fseek(fp, 0, SEEK_SET);
  if (size <= 0) {
    std::fclose(fp);
    return invalid_model("'" + path + "' is empty");
  }
  void* block = std::aligned_alloc(64, (static_cast<size_t>(size) + 63) / 64 * 64 + 64);
  if (!block) {
    std::fclose(fp);
    return Status(StatusCode::kOutOfMemory, "cannot allocate memory for '" + path + "'");
  }
  const size_t got = std::fread(block, 1, static_cast<size_t>(size), fp);
  std::fclose(fp);
  if (got != static_cast<size_t>(size)) {
    std::free(block);
    return io_error("cannot read '" + path + "'");
  }
  std::unique_ptr<MappedFile> f(new MappedFile());
  f->data_ = static_cast<uint8_t*>(block);
  f->size_ = static_cast<size_t>(size);
  *out = std::move(f);
  return Status();
}

void MappedFile::prefetch_range(size_t, size_t) const {}
void MappedFile::release_range(size_t, size_t) const {}
#endif

}  // namespace egp

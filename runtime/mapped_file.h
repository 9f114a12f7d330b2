// A read-only view of a whole file: mmap (POSIX) or a file mapping (Windows), elsewhere the file
// read into an aligned heap block. Weights stay in clean, droppable pages this way.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "base/status.h"

namespace egp {

class MappedFile {
 public:
  static Status open(const std::string& path, std::unique_ptr<MappedFile>* out);
  // Copies `size` bytes into 64-byte-aligned storage owned by the result.
  static Status copy_of(const void* data, size_t size, std::unique_ptr<MappedFile>* out);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  const uint8_t* data() const { return data_; }
  size_t size() const { return size_; }
  // Maps the byte range's pages in one call, ahead of a read (one fault per page costs ~16 us
  // on the VMs we measure on).
  void prefetch_range(size_t offset, size_t length) const;
  // Tells the OS the byte range will not be read again soon (its pages may be dropped).
  void release_range(size_t offset, size_t length) const;

 private:
  MappedFile() = default;
  const uint8_t* data_ = nullptr;
  size_t size_ = 0;
  bool mapped_ = false;
};

}  // namespace egp

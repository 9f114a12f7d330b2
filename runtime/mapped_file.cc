#include "runtime/mapped_file.h"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>

#include "runtime/page_memory.h"

#if defined(__unix__) || defined(__APPLE__)
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#define EGP_HAVE_MMAP 1
#elif defined(_WIN32)
#include <windows.h>
#define EGP_HAVE_WIN32_MAPPING 1
#else
#include <cstdio>
#endif

#include "base/read_file.h"

namespace egp {

MappedFile::~MappedFile() {
#if EGP_HAVE_MMAP
  if (mapped_) {
    munmap(const_cast<uint8_t*>(data_), size_);
    return;
  }
#elif EGP_HAVE_WIN32_MAPPING
  if (mapped_) {
    UnmapViewOfFile(data_);
    return;
  }
#endif
  free_aligned(const_cast<uint8_t*>(data_));
}

Status MappedFile::copy_of(const void* data, size_t size, std::unique_ptr<MappedFile>* out) {
  if (!data && size) return invalid_argument("model buffer is null");
  // Rounding up must not wrap: SIZE_MAX would become a 64-byte block and then a huge copy.
  if (size > SIZE_MAX - 128) return Status(StatusCode::kOutOfMemory, "cannot allocate " + std::to_string(size) + " bytes for the model");
  std::unique_ptr<MappedFile> f(new MappedFile());
  void* block = allocate_aligned(64, (size + 63) / 64 * 64 + 64);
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
  const size_t page = os_page_size();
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
  const size_t page = os_page_size();
  const size_t begin = (offset + page - 1) / page * page;  // whole pages inside the range only
  const size_t end = std::min(offset + length, size_) / page * page;
  if (end > begin) madvise(const_cast<uint8_t*>(data_) + begin, end - begin, MADV_DONTNEED);
}
#elif EGP_HAVE_WIN32_MAPPING
namespace {

std::string win32_error_text(DWORD code) {
  char text[256] = {};
  const DWORD n = FormatMessageA(FORMAT_MESSAGE_FROM_SYSTEM | FORMAT_MESSAGE_IGNORE_INSERTS, nullptr, code, 0, text,
                                 sizeof(text), nullptr);
  std::string s(text, n);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == '.')) s.pop_back();
  return s.empty() ? "error " + std::to_string(code) : s;
}

// Paths are UTF-8 (the C API's convention); Windows wants UTF-16.
std::wstring widened(const std::string& utf8) {
  const int n = MultiByteToWideChar(CP_UTF8, 0, utf8.data(), static_cast<int>(utf8.size()), nullptr, 0);
  std::wstring w(static_cast<size_t>(n), L'\0');
  if (n > 0) MultiByteToWideChar(CP_UTF8, 0, utf8.data(), static_cast<int>(utf8.size()), &w[0], n);
  return w;
}

}  // namespace

// CreateFile2 and the *FromApp mapping calls are what a UWP app container allows; a desktop
// build uses the classic mapping calls, which also run on older Windows and under wine.
Status MappedFile::open(const std::string& path, std::unique_ptr<MappedFile>* out) {
  const std::wstring wide = widened(path);
  if (wide.empty() && !path.empty()) return invalid_argument("'" + path + "' is not valid UTF-8");
  HANDLE file = CreateFile2(wide.c_str(), GENERIC_READ, FILE_SHARE_READ, OPEN_EXISTING, nullptr);
  if (file == INVALID_HANDLE_VALUE) {
    const DWORD error = GetLastError();
    // CreateFile2 says only "access denied" for a directory: name it as the other platforms do.
    WIN32_FILE_ATTRIBUTE_DATA attributes;
    if (GetFileAttributesExW(wide.c_str(), GetFileExInfoStandard, &attributes) &&
        (attributes.dwFileAttributes & FILE_ATTRIBUTE_DIRECTORY))
      return io_error("model file '" + path + "' is a directory (a regular file is needed)");
    return io_error("cannot open model file '" + path + "': " + win32_error_text(error));
  }
  FILE_STANDARD_INFO info{};
  if (!GetFileInformationByHandleEx(file, FileStandardInfo, &info, sizeof(info)) || info.Directory) {
    CloseHandle(file);
    return io_error("model file '" + path + "' is not a regular file (a regular file is needed)");
  }
  const uint64_t size64 = static_cast<uint64_t>(info.EndOfFile.QuadPart);
  if (size64 == 0) {
    CloseHandle(file);
    return invalid_model("'" + path + "' is empty");
  }
  if (size64 > SIZE_MAX) {
    CloseHandle(file);
    return invalid_model("'" + path + "' is too big to map");
  }
#if defined(WINAPI_FAMILY) && WINAPI_FAMILY == WINAPI_FAMILY_APP
  HANDLE mapping = CreateFileMappingFromApp(file, nullptr, PAGE_READONLY, 0, nullptr);
#else
  HANDLE mapping = CreateFileMappingW(file, nullptr, PAGE_READONLY, 0, 0, nullptr);
#endif
  const DWORD mapping_error = GetLastError();
  CloseHandle(file);  // the mapping keeps the file open
  if (!mapping) return io_error("cannot map '" + path + "': " + win32_error_text(mapping_error));
#if defined(WINAPI_FAMILY) && WINAPI_FAMILY == WINAPI_FAMILY_APP
  void* p = MapViewOfFileFromApp(mapping, FILE_MAP_READ, 0, 0);
#else
  void* p = MapViewOfFile(mapping, FILE_MAP_READ, 0, 0, 0);
#endif
  const DWORD view_error = GetLastError();
  CloseHandle(mapping);  // the view keeps the mapping alive
  if (!p) return io_error("cannot map '" + path + "': " + win32_error_text(view_error));
  std::unique_ptr<MappedFile> f(new MappedFile());
  f->data_ = static_cast<const uint8_t*>(p);
  f->size_ = static_cast<size_t>(size64);
  f->mapped_ = true;
  *out = std::move(f);
  return Status();
}

// PrefetchVirtualMemory is desktop-only (not in the app container's API set); there the pages
// fault in on first read.
void MappedFile::prefetch_range(size_t offset, size_t length) const {
#if !(defined(WINAPI_FAMILY) && WINAPI_FAMILY == WINAPI_FAMILY_APP)
  if (!mapped_ || offset >= size_) return;
  WIN32_MEMORY_RANGE_ENTRY range;
  range.VirtualAddress = const_cast<uint8_t*>(data_) + offset;
  range.NumberOfBytes = std::min(length, size_ - offset);
  PrefetchVirtualMemory(GetCurrentProcess(), 1, &range, 0);  // advisory
#else
  (void)offset;
  (void)length;
#endif
}

// Clean file-backed pages are dropped by the memory manager under pressure anyway; Windows has
// no per-range "not needed" call for a read-only file view.
void MappedFile::release_range(size_t, size_t) const {}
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
  void* block = allocate_aligned(64, (static_cast<size_t>(size) + 63) / 64 * 64 + 64);
  if (!block) {
    std::fclose(fp);
    return Status(StatusCode::kOutOfMemory, "cannot allocate memory for '" + path + "'");
  }
  const size_t got = std::fread(block, 1, static_cast<size_t>(size), fp);
  std::fclose(fp);
  if (got != static_cast<size_t>(size)) {
    free_aligned(block);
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

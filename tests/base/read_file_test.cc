// read_regular_file: what every input path goes through. Directories, FIFOs and devices are
// refused by name without blocking or reading; a file is never read past its allowed size. (The
// model mapping opens its own: tests/runtime/mapped_file_test.cc.)
#include <doctest/doctest.h>

#if defined(_WIN32)
#include <windows.h>
#else
#include <sys/stat.h>
#include <unistd.h>
#endif

#include <chrono>
#include <filesystem>
#include <fstream>

#include "base/read_file.h"

namespace egp {
namespace {

namespace fs = std::filesystem;

int process_id() {
#if defined(_WIN32)
  return static_cast<int>(GetCurrentProcessId());
#else
  return ::getpid();
#endif
}

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("egp_read_file_" + std::to_string(process_id()));
  fs::create_directories(dir);
  return dir;
}

TEST_CASE("read_regular_file: a directory and a missing file are refused by name") {
  const fs::path dir = scratch();
  std::vector<uint8_t> bytes;
  Status s = read_regular_file(dir.string(), 100, "test file", &bytes);
  CHECK(s.code() == StatusCode::kIoError);
  CHECK(s.message() == "test file '" + dir.string() + "' is a directory (a regular file is needed)");
  s = read_regular_file((dir / "missing").string(), 100, "test file", &bytes);
  CHECK(s.code() == StatusCode::kIoError);
  CHECK(s.message().find("cannot open test file '" + (dir / "missing").string() + "': ") == 0);
  fs::remove_all(dir);
}

// Windows has neither FIFOs nor /dev; its device names (NUL, CON) are not files either, but wine's
// C runtime cannot stat them, so there is nothing to check them against here.
#if !defined(_WIN32)
TEST_CASE("read_regular_file: FIFOs and devices are refused by name, at once") {
  const fs::path dir = scratch();
  const fs::path fifo = dir / "no_writer.fifo";
  fs::remove(fifo);
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  std::vector<uint8_t> bytes;
  const auto t0 = std::chrono::steady_clock::now();
  Status s = read_regular_file(fifo.string(), 100, "test file", &bytes);
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(1));  // no blocking open
  CHECK(s.code() == StatusCode::kIoError);
  CHECK(s.message() == "test file '" + fifo.string() + "' is a FIFO (a regular file is needed)");
  s = read_regular_file("/dev/zero", 100, "test file", &bytes);
  CHECK(s.message() == "test file '/dev/zero' is not a regular file (a regular file is needed)");
  fs::remove_all(dir);
}
#endif

TEST_CASE("read_regular_file: at most max_bytes, and a longer file is an error naming both sizes") {
  const fs::path dir = scratch();
  const fs::path file = dir / "ten.bin";
  std::ofstream(file, std::ios::binary) << "0123456789";
  std::vector<uint8_t> bytes;
  REQUIRE(read_regular_file(file.string(), 10, "test file", &bytes).ok());
  CHECK(std::string(bytes.begin(), bytes.end()) == "0123456789");
  REQUIRE(read_regular_file(file.string(), 1000, "test file", &bytes).ok());
  CHECK(bytes.size() == 10);
  const Status s = read_regular_file(file.string(), 9, "test file", &bytes);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(s.message().find("has 10 bytes, more than the 9") != std::string::npos);
  std::ofstream(dir / "empty.bin", std::ios::binary);
  REQUIRE(read_regular_file((dir / "empty.bin").string(), 0, "test file", &bytes).ok());
  CHECK(bytes.empty());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace egp

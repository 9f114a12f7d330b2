// Writing whole files from the test-input generators (egp_write_test_inputs, egp_write_bad_inputs).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace egp::test {

inline bool write_file(const std::string& path, const void* data, size_t size) {
  std::ofstream f(path, std::ios::binary);
  f.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  return static_cast<bool>(f);
}

inline bool write_file(const std::string& path, const std::vector<uint8_t>& bytes) {
  return write_file(path, bytes.data(), bytes.size());
}

inline bool write_text_file(const std::string& path, const std::string& text) {
  return write_file(path, text.data(), text.size());
}

// The main of a generator run as `TOOL DIR`: `write(DIR)` writes everything, false on any
// failure. Exits 0, 1 after a failed write, 2 on a wrong command line.
template <typename WriteAll>
int generator_main(int argc, char** argv, const char* tool, WriteAll write) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", tool);
    return 2;
  }
  const std::string dir = argv[1];
  if (!write(dir)) {
    std::fprintf(stderr, "%s: cannot write into %s\n", tool, dir.c_str());
    return 1;
  }
  return 0;
}

}  // namespace egp::test

// Writing whole files from the test-input generators (egp_write_test_inputs, egp_write_bad_inputs).
#pragma once

#include <cstddef>
#include <fstream>
#include <string>

namespace egp::test {

inline bool write_file(const std::string& path, const void* data, size_t size) {
  std::ofstream f(path, std::ios::binary);
  f.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  return static_cast<bool>(f);
}

inline bool write_text_file(const std::string& path, const std::string& text) {
  return write_file(path, text.data(), text.size());
}

}  // namespace egp::test

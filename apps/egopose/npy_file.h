// Reading and writing NumPy .npy arrays and uncompressed .npz archives (what np.save and
// np.savez write). Used by the CLI (`egopose run --input X.npy`) and by the parity tests.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "base/status.h"

namespace egp {

struct NpyArray {
  std::vector<int64_t> shape;
  std::vector<float> data;  // float32 arrays only: every tensor this project exchanges is fp32

  int64_t numel() const;
};

// Parses a .npy held in memory; `where` names the source in error messages.
Status parse_npy(const uint8_t* bytes, size_t size, const std::string& where, NpyArray* out);
Status read_npy(const std::string& path, NpyArray* out);
Status write_npy(const std::string& path, const std::vector<int64_t>& shape, const float* data);
// Reads every member of an np.savez archive (stored, not deflated); keys lose the ".npy".
Status read_npz(const std::string& path, std::map<std::string, NpyArray>* out);

}  // namespace egp

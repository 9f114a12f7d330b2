#include "apps/egopose/npy_file.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>

#include "base/read_file.h"
#include "base/write_file.h"

namespace egp {
namespace {

constexpr char kNpyMagic[] = "\x93NUMPY";

// np.save output of anything this project exchanges is far below this; a larger file is an error.
constexpr size_t kMaxNpyFileBytes = size_t{1} << 31;

uint32_t read_le(const uint8_t* p, int bytes) {
  uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<uint32_t>(p[i]) << (8 * i);
  return v;
}

// Pulls the value of 'key': out of the header dict, e.g. "'descr': '<f4'" -> "'<f4'".
std::string header_field(const std::string& header, const std::string& key) {
  size_t at = header.find("'" + key + "'");
  if (at == std::string::npos) return "";
  at = header.find(':', at);
  if (at == std::string::npos) return "";
  size_t begin = header.find_first_not_of(' ', at + 1);
  if (begin == std::string::npos) return "";
  size_t end = header[begin] == '(' ? header.find(')', begin) + 1 : header.find(',', begin);
  return header.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

}  // namespace

int64_t NpyArray::numel() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

Status parse_npy(const uint8_t* bytes, size_t size, const std::string& where, NpyArray* out) {
  if (size < 10 || std::memcmp(bytes, kNpyMagic, 6) != 0) return invalid_argument(where + ": not a .npy file");
  const int major = bytes[6];
  const size_t len_bytes = major == 1 ? 2 : 4;
  if (size < 8 + len_bytes) return invalid_argument(where + ": truncated .npy header");
  const size_t header_len = read_le(bytes + 8, static_cast<int>(len_bytes));
  const size_t data_at = 8 + len_bytes + header_len;
  if (data_at > size) return invalid_argument(where + ": truncated .npy header");
  const std::string header(reinterpret_cast<const char*>(bytes + 8 + len_bytes), header_len);

  const std::string descr = header_field(header, "descr");
  if (descr != "'<f4'") return unsupported(where + ": dtype " + descr + " (only little-endian float32 '<f4')");
  if (header_field(header, "fortran_order") != "False") return unsupported(where + ": Fortran-ordered array");
  std::string dims = header_field(header, "shape");
  if (dims.size() < 2 || dims.front() != '(') return invalid_argument(where + ": bad shape in .npy header");
  out->shape.clear();
  std::stringstream ss(dims.substr(1, dims.size() - 2));
  int64_t n = 1;
  for (std::string item; std::getline(ss, item, ',');) {
    if (item.find_first_not_of(' ') == std::string::npos) continue;
    errno = 0;
    char* end = nullptr;
    const long long d = std::strtoll(item.c_str(), &end, 10);
    if (errno || end == item.c_str() || std::string(end).find_first_not_of(' ') != std::string::npos)
      return invalid_argument(where + ": shape entry '" + item + "' is not an integer");
    if (d < 0) return invalid_argument(where + ": negative dimension " + std::to_string(d));
    // The element count must fit int64 (and the data must fit the file, checked below).
    if (d > 0 && n > std::numeric_limits<int64_t>::max() / d)
      return invalid_argument(where + ": shape " + dims + " has more elements than fit in 64 bits");
    n *= d;
    out->shape.push_back(d);
  }
  if (static_cast<uint64_t>(n) > (size - data_at) / 4)
    return invalid_argument(where + ": truncated data (" + std::to_string(n) + " floats expected)");
  out->data.resize(static_cast<size_t>(n));
  if (n) std::memcpy(out->data.data(), bytes + data_at, static_cast<size_t>(n) * 4);
  return Status();
}

Status read_npy(const std::string& path, NpyArray* out) {
  std::vector<uint8_t> bytes;
  EGP_RETURN_IF_ERROR(read_regular_file(path, kMaxNpyFileBytes, ".npy file", &bytes));
  return parse_npy(bytes.data(), bytes.size(), path, out);
}

Status write_npy(const std::string& path, const std::vector<int64_t>& shape, const float* data) {
  std::string dims;
  int64_t n = 1;
  for (int64_t d : shape) {
    dims += std::to_string(d) + ", ";
    n *= d;
  }
  if (shape.size() > 1) dims.resize(dims.size() - 1);  // "(2, 3)" but "(2,)"
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + dims + "), }";
  // Pad so the data starts on a 64-byte boundary, as NumPy does.
  const size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header.push_back('\n');
  const uint8_t prefix[10] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0,
                              static_cast<uint8_t>(header.size() & 0xff), static_cast<uint8_t>(header.size() >> 8)};
  std::vector<uint8_t> bytes(prefix, prefix + sizeof(prefix));
  bytes.insert(bytes.end(), header.begin(), header.end());
  const auto* values = reinterpret_cast<const uint8_t*>(data);
  bytes.insert(bytes.end(), values, values + n * 4);
  return write_file_atomically(path, bytes.data(), bytes.size());
}

Status read_npz(const std::string& path, std::map<std::string, NpyArray>* out) {
  std::vector<uint8_t> bytes;
  EGP_RETURN_IF_ERROR(read_regular_file(path, kMaxNpyFileBytes, ".npz file", &bytes));
  out->clear();
  // Walk the local file headers (PK\3\4); np.savez stores members without compression.
  size_t at = 0;
  while (at + 30 <= bytes.size() && read_le(&bytes[at], 4) == 0x04034b50) {
    const uint8_t* h = &bytes[at];
    const uint32_t method = read_le(h + 8, 2);
    const uint32_t flags = read_le(h + 6, 2);
    uint64_t comp_size = read_le(h + 18, 4);
    const uint32_t name_len = read_le(h + 26, 2), extra_len = read_le(h + 28, 2);
    if (at + 30 + name_len + extra_len > bytes.size()) return invalid_argument(path + ": truncated .npz");
    std::string name(reinterpret_cast<const char*>(h + 30), name_len);
    // Zip64 members keep their real size in the extra field (id 0x0001).
    const uint8_t* extra = h + 30 + name_len;
    for (uint32_t e = 0; e + 4 <= extra_len;) {
      const uint32_t id = read_le(extra + e, 2), len = read_le(extra + e + 2, 2);
      if (id == 1 && len >= 16 && e + 4 + 16 <= extra_len) {
        comp_size = 0;
        for (int i = 0; i < 8; ++i) comp_size |= static_cast<uint64_t>(extra[e + 4 + 8 + i]) << (8 * i);
      }
      e += 4 + len;
    }
    if (method != 0) return unsupported(path + ": member '" + name + "' is compressed (use np.savez, not savez_compressed)");
    if (flags & 8) return unsupported(path + ": member '" + name + "' uses a data descriptor");
    const size_t data_at = at + 30 + name_len + extra_len;
    if (comp_size > bytes.size() - data_at) return invalid_argument(path + ": truncated member '" + name + "'");
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".npy") == 0) name.resize(name.size() - 4);
    EGP_RETURN_IF_ERROR(parse_npy(&bytes[data_at], comp_size, path + ":" + name, &(*out)[name]));
    at = data_at + comp_size;
  }
  if (out->empty()) return invalid_argument(path + ": not an .npz archive (no members found)");
  return Status();
}

}  // namespace egp

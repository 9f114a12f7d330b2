#include "apps/egopose/network_input.h"

#include <cmath>
#include <vector>

#include "apps/egopose/npy_file.h"
#include "apps/egopose/tensor_layout.h"

namespace egp::cli {

Status load_input(const std::string& path, const TensorView& input) {
  NpyArray a;
  EGP_RETURN_IF_ERROR(read_npy(path, &a));
  for (size_t i = 0; i < a.data.size(); ++i)
    if (!std::isfinite(a.data[i]))
      return invalid_argument(path + ": element " + std::to_string(i) + " is " + std::to_string(a.data[i]) +
                              "; egopose takes finite inputs only (NaN and Inf are rejected)");
  const auto& s = input.shape;  // [1,H,W,C]
  if (a.shape == std::vector<int64_t>{1, s[3], s[1], s[2]}) {
    nchw_to_nhwc(a.data.data(), static_cast<size_t>(s[3]), static_cast<size_t>(s[1]), static_cast<size_t>(s[2]), input.data);
    return Status();
  }
  if (a.shape == s) {
    std::copy(a.data.begin(), a.data.end(), input.data);
    return Status();
  }
  std::string got;
  for (int64_t d : a.shape) got += std::to_string(d) + " ";
  return invalid_argument(path + ": shape (" + got + ") is neither the model's NCHW (1," + std::to_string(s[3]) + "," +
                          std::to_string(s[1]) + "," + std::to_string(s[2]) + ") nor its NHWC form");
}

}  // namespace egp::cli

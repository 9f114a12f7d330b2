// A network input tensor from a .npy file, for `egopose run` and `egopose bench --input`.
#pragma once

#include <string>

#include "base/status.h"
#include "runtime/session.h"

namespace egp::cli {

// Accepts the exported NCHW input (1,3,H,W) or an NHWC one (1,H,W,3) and fills the session input.
// NaN or Inf anywhere is an error naming the element: a camera frame is never NaN or Inf, so such
// an input is a mistake upstream, and outputs computed from it would only hide that.
Status load_input(const std::string& path, const TensorView& input);

}  // namespace egp::cli

#include "platform/post/camera.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "base/read_file.h"

namespace egp {
namespace {

// A camera file is one line of at most six numbers; anything much longer is not one.
constexpr size_t kMaxCameraFileBytes = 4096;

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace

CameraIntrinsics hololens2_pv_camera() {
  CameraIntrinsics c;
  c.fx = 687.7084133264314;
  c.fy = 688.8967461985196;
  c.cx = 435.87585657815976;
  c.cy = 242.48218786961218;
  c.tz_scale = 1000.0;
  return c;
}

namespace {

// One named value against its sane range (camera.h). Non-finite values fail first, by name.
Status check_range(const char* name, double v, double lo, double hi, const char* unit) {
  if (!std::isfinite(v)) return invalid_argument(std::string("camera: ") + name + " is not finite");
  if (lo > 0 && v <= 0) return invalid_argument(std::string("camera: ") + name + " must be positive, got " + num(v));
  if (v < lo || v > hi)
    return invalid_argument(std::string("camera: ") + name + " " + num(v) + " is outside the sane range [" + num(lo) +
                            ", " + num(hi) + "]" + unit);
  return Status();
}

}  // namespace

Status check_camera(const CameraIntrinsics& c) {
  EGP_RETURN_IF_ERROR(check_range("focal length fx", c.fx, kMinFocalPx, kMaxFocalPx, " px"));
  EGP_RETURN_IF_ERROR(check_range("focal length fy", c.fy, kMinFocalPx, kMaxFocalPx, " px"));
  EGP_RETURN_IF_ERROR(check_range("cx", c.cx, -kMaxPrincipalPointPx, kMaxPrincipalPointPx, " px"));
  EGP_RETURN_IF_ERROR(check_range("cy", c.cy, -kMaxPrincipalPointPx, kMaxPrincipalPointPx, " px"));
  return check_range("tz_scale", c.tz_scale, kMinTzScale, kMaxTzScale, "");
}

Status check_camera_params(const CameraParams& p) {
  EGP_RETURN_IF_ERROR(check_range("focal length fx", p.fx, kMinFocalPx, kMaxFocalPx, " px"));
  EGP_RETURN_IF_ERROR(check_range("focal length fy", p.fy, kMinFocalPx, kMaxFocalPx, " px"));
  EGP_RETURN_IF_ERROR(check_range("px", p.px, -kMaxPrincipalPointPx, kMaxPrincipalPointPx, " px"));
  EGP_RETURN_IF_ERROR(check_range("py", p.py, -kMaxPrincipalPointPx, kMaxPrincipalPointPx, " px"));
  EGP_RETURN_IF_ERROR(check_range("tz_scale", p.tz_scale, kMinTzScale, kMaxTzScale, ""));
  return check_range("image_scale", p.image_scale, kMinImageScale, kMaxImageScale, "");
}

Status parse_camera_text(const std::string& text, const std::string& where, CameraParams* out) {
  if (!out) return invalid_argument(where + ": output is null");
  static const char* const kNames[6] = {"fx", "fy", "px", "py", "tz_scale", "image_scale"};
  std::string t = text;
  for (char& ch : t)
    if (ch == ',' || ch == ';' || ch == '\t' || ch == '\r' || ch == '\n') ch = ' ';
  std::istringstream in(t);
  std::vector<double> v;
  std::string token;
  while (in >> token) {
    if (v.size() == 6)
      return invalid_argument(where + ": more than 6 values (expected fx fy px py tz_scale image_scale)");
    const char* name = kNames[v.size()];
    errno = 0;
    char* end = nullptr;
    const double d = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end || errno == ERANGE)
      return invalid_argument(where + ": " + name + " is not a number: '" + token + "'");
    if (!std::isfinite(d)) return invalid_argument(where + ": " + name + " is not finite ('" + token + "')");
    v.push_back(d);
  }
  if (v.size() != 4 && v.size() != 6) {
    const size_t have = v.size();
    const char* missing = have < 4 ? kNames[have] : kNames[5];
    return invalid_argument(where + ": " + std::to_string(have) +
                            " values; expected 6 (fx fy px py tz_scale image_scale) or 4 (fx fy cx cy); " + missing +
                            " is missing");
  }
  CameraParams p;
  p.fx = v[0];
  p.fy = v[1];
  p.px = v[2];
  p.py = v[3];
  if (v.size() == 6) {
    p.tz_scale = v[4];
    p.image_scale = v[5];
  }
  Status st = check_camera_params(p);
  if (!st.ok()) return invalid_argument(where + ": " + st.message());
  *out = p;
  return Status();
}

Status read_camera_file(const std::string& path, CameraParams* out) {
  std::vector<uint8_t> bytes;
  EGP_RETURN_IF_ERROR(read_regular_file(path, kMaxCameraFileBytes, "camera file", &bytes));
  return parse_camera_text(std::string(bytes.begin(), bytes.end()), path, out);
}

Status camera_from_params(const CameraParams& p, CameraIntrinsics* out) {
  EGP_RETURN_IF_ERROR(check_camera_params(p));
  if (p.image_scale != 1.0)
    return invalid_argument("camera: image_scale " + num(p.image_scale) +
                            " is not supported for the real camera (the engine derives the resize scale from its crop); "
                            "give intrinsics at the frame's resolution with image_scale 1");
  out->fx = p.fx;
  out->fy = p.fy;
  out->cx = p.px;
  out->cy = p.py;
  out->tz_scale = p.tz_scale;
  return Status();
}

DecodeParams make_decode_params(DecodeMode mode, const CameraIntrinsics& camera, const CameraParams& original,
                                int crop_x, int crop_y, int crop_size, int input_size) {
  DecodeParams d;
  d.input_size = input_size;
  d.crop_scale = static_cast<double>(input_size) / crop_size;
  d.crop_x = crop_x;
  d.crop_y = crop_y;
  if (mode == DecodeMode::kOriginal) {
    d.fx = original.fx;
    d.fy = original.fy;
    d.px = original.px;
    d.py = original.py;
    d.tz_scale = original.tz_scale;
    d.image_scale = original.image_scale;
    d.box_scale = original.image_scale;
    return d;
  }
  const double s = d.crop_scale;
  const double f = 0.5 * (camera.fx + camera.fy);
  const double f_train = kTrainingFocal * input_size / kTrainingInputSize;
  const double c_train = 0.5 * input_size;  // 128 at 256
  d.fx = camera.fx;
  d.fy = camera.fy;
  d.px = camera.cx - crop_x;
  d.py = camera.cy - crop_y;
  d.tz_scale = camera.tz_scale;
  d.image_scale = s;
  d.box_scale = s;
  d.depth_scale = s * f / f_train;
  d.hx_x = f / camera.fx;
  d.hx_z = (c_train - s * d.px) * f / (f_train * camera.fx);
  d.hy_y = f / camera.fy;
  d.hy_z = (c_train - s * d.py) * f / (f_train * camera.fy);
  d.hz_z = d.depth_scale;
  return d;
}

int focal_matched_crop(const CameraIntrinsics& camera, int input_size) {
  const double f = 0.5 * (camera.fx + camera.fy);
  const double f_train = kTrainingFocal * input_size / kTrainingInputSize;
  return static_cast<int>(std::lround(input_size * f / f_train));
}

}  // namespace egp

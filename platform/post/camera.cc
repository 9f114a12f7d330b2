#include "platform/post/camera.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

namespace egp {
namespace {

bool positive_finite(double v) { return std::isfinite(v) && v > 0; }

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

Status check_camera(const CameraIntrinsics& c) {
  if (!positive_finite(c.fx) || !positive_finite(c.fy))
    return invalid_argument("camera: focal lengths must be finite and positive, got fx " + num(c.fx) + ", fy " + num(c.fy));
  if (!std::isfinite(c.cx) || !std::isfinite(c.cy))
    return invalid_argument("camera: the principal point must be finite, got (" + num(c.cx) + ", " + num(c.cy) + ")");
  if (!positive_finite(c.tz_scale))
    return invalid_argument("camera: tz_scale must be finite and positive, got " + num(c.tz_scale));
  return Status();
}

Status check_camera_params(const CameraParams& p) {
  const double values[6] = {p.fx, p.fy, p.px, p.py, p.tz_scale, p.image_scale};
  static const char* const kNames[6] = {"fx", "fy", "px", "py", "tz_scale", "image_scale"};
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(values[i])) return invalid_argument(std::string("camera: ") + kNames[i] + " is not finite");
    if (i != 2 && i != 3 && values[i] <= 0)
      return invalid_argument(std::string("camera: ") + kNames[i] + " must be positive, got " + num(values[i]));
  }
  return Status();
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
  std::ifstream f(path, std::ios::binary);
  if (!f) return io_error("cannot open camera file '" + path + "'");
  std::ostringstream s;
  s << f.rdbuf();
  return parse_camera_text(s.str(), path, out);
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

// Camera intrinsics and the per-frame decoding parameters (docs/network.md, "Decoding" and "Camera and crop").
//
// The network regresses the drill's translation as a centre point (u, v) in input pixels plus a
// depth Tz, and learned depth-from-size for the training camera: fx = fy = 480 px on a 256 x 256
// image (docs/network.md, "Decoding"). Decoding needs the 6-vector [fx, fy, px, py, tz_scale, image_scale]:
//   u' = u / image_scale,  Tz = tz_raw · tz_scale · depth_scale  (mm),
//   Tx = (u' - px) · Tz / fx,  Ty = (v' - py) · Tz / fy,  metres = mm / 1000.
// Two ways to fill it:
//  - kConsistent (default): the real camera, corrected for the crop. For a crop at (ox, oy) of
//    side c resized to S (s = S / c): px = cx - ox, py = cy - oy, image_scale = s, the real fx/fy,
//    and depth_scale = s · f / f_train, where f = (fx + fy) / 2 and f_train = 480 · S / 256
//    (the training focal at this input size). With a crop of side S · f / f_train (the "focal-
//    matched" crop the engine picks by default) the network sees the training focal, s·f = f_train,
//    and depth_scale is 1.
//  - kOriginal: what the original workstation did — the training camera (camera_params.txt:
//    480, 480, 128, 128, 1000, 1) or any 6-vector given, used verbatim; no crop correction. The
//    box is divided by the 6-vector's image_scale too (DecodeParams::box_scale).
// Hand joints are camera-frame points of the same virtual training camera. kConsistent maps
// them by the same correction as the drill (project with the training camera, then decode with
// the real one; the map is linear: X' = (f/fx)·X + ((c_t - s·px)·f / (f_train·fx))·Z, likewise Y',
// Z' = depth_scale·Z); kOriginal leaves them as regressed.
// Not corrected in either mode: the rotation seen through an off-centre crop (the crop's optical
// axis differs from the camera's by up to atan(offset / f)), and the half-pixel offset between
// the network's pixel-edge coordinates and OpenCV's pixel-centre principal point.
#pragma once

#include <string>

#include "base/status.h"

namespace egp {

// Intrinsics of the real camera in frame pixels (OpenCV convention), plus the depth unit the
// network's tz output is scaled by (1000: tz_raw is metres, Tz is mm).
struct CameraIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double tz_scale = 1000.0;
};

// The original's 6-vector, as in camera_params.txt.
struct CameraParams {
  double fx = 480, fy = 480, px = 128, py = 128, tz_scale = 1000, image_scale = 1;
};

enum class DecodeMode : int { kConsistent = 0, kOriginal = 1 };

constexpr double kTrainingFocal = 480.0;      // px, at a 256 x 256 input
constexpr double kTrainingInputSize = 256.0;

// HoloLens 2 PV camera at 896 x 504 (camera_params_hololens2.txt): the engine's default camera.
CameraIntrinsics hololens2_pv_camera();
constexpr int kHololens2PvWidth = 896;
constexpr int kHololens2PvHeight = 504;

// Sane ranges of the camera values: wide enough for any real camera at up to kMaxFrameSide
// pixels, narrow enough that decoding stays finite (fx = 1e308 gave a 1-px crop and an infinite
// translation). Values outside are errors naming the value.
constexpr double kMinFocalPx = 10, kMaxFocalPx = 1e6;
constexpr double kMaxPrincipalPointPx = 1e5;  // |cx|, |cy|, |px|, |py|
constexpr double kMinTzScale = 1e-3, kMaxTzScale = 1e6;
constexpr double kMinImageScale = 1e-3, kMaxImageScale = 1e3;

Status check_camera(const CameraIntrinsics& camera);
Status check_camera_params(const CameraParams& params);

// Parses a camera file: one line of 6 numbers (fx fy px py tz_scale image_scale, the original's
// camera_params.txt, whitespace- or comma-separated) or 4 (fx fy cx cy; tz_scale 1000). Missing,
// extra, unparsable or non-finite values, non-positive focal lengths or scales are errors that
// name the value and `where`.
Status parse_camera_text(const std::string& text, const std::string& where, CameraParams* out);
Status read_camera_file(const std::string& path, CameraParams* out);
// The real camera a 6-vector describes in kConsistent mode: image_scale must be 1 (the engine
// computes the resize scale from its own crop).
Status camera_from_params(const CameraParams& params, CameraIntrinsics* out);

// Everything the decoder needs besides the raw outputs.
struct DecodeParams {
  double fx = 480, fy = 480, px = 128, py = 128, tz_scale = 1000, image_scale = 1;
  double depth_scale = 1;
  // Hand joints: X' = hx_x·X + hx_z·Z, Y' = hy_y·Y + hy_z·Z, Z' = hz_z·Z (identity = as regressed).
  double hx_x = 1, hx_z = 0, hy_y = 1, hy_z = 0, hz_z = 1;
  // Network input pixels -> frame pixels: frame = input / crop_scale + crop offset.
  double crop_scale = 1, crop_x = 0, crop_y = 0;
  // Network input pixels -> the reported box: box = input / box_scale + crop offset. kConsistent:
  // crop_scale (frame pixels). kOriginal: the 6-vector's image_scale, as the original's
  // evaluation divides its boxes by the scale it gave the network (`boxes /= scale`); frame
  // pixels only when image_scale is 1 and the crop is S.
  double box_scale = 1;
  int input_size = 256;
};

// crop_x/crop_y/crop_size: the square the network saw, in frame pixels.
DecodeParams make_decode_params(DecodeMode mode, const CameraIntrinsics& camera, const CameraParams& original,
                                int crop_x, int crop_y, int crop_size, int input_size);

// The crop side at which the network sees the training focal length: S · f / f_train, rounded.
int focal_matched_crop(const CameraIntrinsics& camera, int input_size);

}  // namespace egp

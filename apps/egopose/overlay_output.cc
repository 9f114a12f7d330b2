#include "apps/egopose/overlay_output.h"

#include <algorithm>
#include <cctype>

#include "apps/egopose/image_file_check.h"
#include "base/read_file.h"
#ifdef EGP_HAVE_OVERLAY
#include <opencv2/imgcodecs.hpp>

#include "apps/egopose/pose_overlay.h"
#endif

namespace egp::cli {

bool is_image_file_name(const std::string& path) {
  std::string lower = path;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* ext : {".png", ".jpg", ".jpeg"}) {
    const std::string e = ext;
    if (lower.size() > e.size() && lower.compare(lower.size() - e.size(), e.size(), e) == 0) return true;
  }
  return false;
}

#ifdef EGP_HAVE_OVERLAY

// A compressed frame larger than this is not a camera frame.
constexpr size_t kMaxImageFileBytes = 256u << 20;

bool have_pictures() { return true; }

Status write_overlay(const std::string& path, const Frame& frame, const PoseResult& result,
                     const CameraIntrinsics& camera) {
  cv::Mat bgr;
  EGP_RETURN_IF_ERROR(overlay::frame_to_bgr(frame, &bgr));
  overlay::draw_pose(result, camera, &bgr);
  return overlay::write_image(path, bgr);
}

Status read_image_frame(const std::string& path, std::vector<uint8_t>* pixels, Frame* frame) {
  std::vector<uint8_t> bytes;
  EGP_RETURN_IF_ERROR(read_regular_file(path, kMaxImageFileBytes, "image file", &bytes));
  if (bytes.size() > kMaxImageFileBytes) return invalid_argument("image file '" + path + "' is larger than 256 MiB");
  const std::string problem = image_container_problem(bytes);
  if (!problem.empty()) return invalid_argument("image file '" + path + "': " + problem);
  cv::Mat bgr;
  try {
    bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return invalid_argument("image file '" + path + "' cannot be decoded: " + e.what());
  }
  if (bgr.empty()) return invalid_argument("image file '" + path + "' is not a PNG or JPEG image OpenCV can decode");
  if (bgr.cols > kMaxFrameSide || bgr.rows > kMaxFrameSide)
    return invalid_argument("image file '" + path + "' is " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                            "; frames are at most " + std::to_string(kMaxFrameSide) + " per side");
  pixels->assign(bgr.data, bgr.data + bgr.total() * 3);
  return make_frame(PixelFormat::kBgr8, bgr.cols, bgr.rows, 0, pixels->data(), pixels->size(), frame);
}

#else

bool have_pictures() { return false; }

Status write_overlay(const std::string& path, const Frame&, const PoseResult&, const CameraIntrinsics&) {
  return unsupported("cannot write '" + path + "': this egopose was built without OpenCV (overlays need imgproc/imgcodecs)");
}

Status read_image_frame(const std::string& path, std::vector<uint8_t>*, Frame*) {
  return unsupported("cannot read '" + path + "': this egopose was built without OpenCV (PNG/JPEG frames need imgcodecs)");
}

#endif

}  // namespace egp::cli

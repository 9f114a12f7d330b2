#include "apps/egopose/pose_overlay.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/write_file.h"

namespace egp::overlay {
namespace {

// Copies `rows` rows of `row_bytes` from a strided plane into dst, back to back.
uint8_t* copy_plane(const uint8_t* src, int stride, size_t row_bytes, int rows, uint8_t* dst) {
  for (int y = 0; y < rows; ++y, dst += row_bytes) std::memcpy(dst, src + static_cast<size_t>(y) * stride, row_bytes);
  return dst;
}

cv::Point to_point(const cv::Point2d& p) { return cv::Point(cvRound(p.x), cvRound(p.y)); }

}  // namespace

Status frame_to_bgr(const Frame& frame, cv::Mat* bgr_out) {
  if (!bgr_out) return invalid_argument("frame_to_bgr: output is null");
  Status st = check_frame(frame);
  if (!st.ok()) return st;
  const int w = frame.width, h = frame.height;
  switch (frame.format) {
    case PixelFormat::kNv12:
    case PixelFormat::kI420: {
      // OpenCV wants the 4:2:0 planes back to back in one (h * 3/2) x w image.
      cv::Mat yuv(h + h / 2, w, CV_8UC1);
      uint8_t* dst = yuv.data;
      for (int p = 0; p < plane_count(frame.format); ++p)
        dst = copy_plane(frame.planes[p], frame.strides[p], plane_row_bytes(frame.format, w, p),
                         plane_rows(frame.format, h, p), dst);
      cv::cvtColor(yuv, *bgr_out, frame.format == PixelFormat::kNv12 ? cv::COLOR_YUV2BGR_NV12 : cv::COLOR_YUV2BGR_I420);
      return Status();
    }
    case PixelFormat::kBgra8:
    case PixelFormat::kBgr8:
    case PixelFormat::kRgb8: {
      const int channels = frame.format == PixelFormat::kBgra8 ? 4 : 3;
      const cv::Mat packed(h, w, CV_8UC(channels), const_cast<uint8_t*>(frame.planes[0]),
                           static_cast<size_t>(frame.strides[0]));
      if (frame.format == PixelFormat::kBgr8) packed.copyTo(*bgr_out);
      else cv::cvtColor(packed, *bgr_out, frame.format == PixelFormat::kBgra8 ? cv::COLOR_BGRA2BGR : cv::COLOR_RGB2BGR);
      return Status();
    }
  }
  return invalid_argument("frame_to_bgr: unknown pixel format");
}

bool project(const CameraIntrinsics& camera, const Eigen::Vector3d& p, cv::Point2d* pixel_out) {
  if (!(p.z() > 1e-6) || !p.allFinite()) return false;
  *pixel_out = cv::Point2d(camera.fx * p.x() / p.z() + camera.cx, camera.fy * p.y() / p.z() + camera.cy);
  return std::isfinite(pixel_out->x) && std::isfinite(pixel_out->y) && std::fabs(pixel_out->x) < 1e6 &&
         std::fabs(pixel_out->y) < 1e6;
}

const std::vector<std::pair<int, int>>& hand_bones() {
  static const std::vector<std::pair<int, int>> bones = [] {
    std::vector<std::pair<int, int>> b;
    for (int finger = 0; finger < 5; ++finger) {
      const int base = 1 + 4 * finger;
      b.emplace_back(0, base);
      for (int k = 0; k < 3; ++k) b.emplace_back(base + k, base + k + 1);
    }
    return b;
  }();
  return bones;
}

void draw_pose(const PoseResult& r, const CameraIntrinsics& camera, cv::Mat* bgr) {
  const int thickness = std::max(1, bgr->cols / 400);
  cv::rectangle(*bgr, cv::Rect(r.crop.x, r.crop.y, r.crop.size, r.crop.size), kCropColour, thickness);
  if (r.detected) {
    const float* box = r.box_frame;  // r.box is not in frame pixels in kOriginal with image_scale != 1
    cv::rectangle(*bgr, cv::Point(cvRound(box[0]), cvRound(box[1])), cv::Point(cvRound(box[2]), cvRound(box[3])),
                  kBoxColour, thickness);
    // Hand first, so that the axes stay visible where they cross it.
    cv::Point2d joints[kHandJoints];
    bool visible[kHandJoints];
    for (int j = 0; j < kHandJoints; ++j)
      visible[j] = project(camera, Eigen::Vector3d(r.hand[3 * j], r.hand[3 * j + 1], r.hand[3 * j + 2]), &joints[j]);
    for (const auto& [a, b] : hand_bones())
      if (visible[a] && visible[b]) cv::line(*bgr, to_point(joints[a]), to_point(joints[b]), kBoneColour, thickness, cv::LINE_AA);
    for (int j = 0; j < kHandJoints; ++j)
      if (visible[j]) cv::circle(*bgr, to_point(joints[j]), 2 + thickness, kJointColour, cv::FILLED, cv::LINE_AA);
    cv::Point2d origin;
    if (project(camera, r.translation, &origin)) {
      for (int axis = 0; axis < 3; ++axis) {
        cv::Point2d end;
        const Eigen::Vector3d tip = r.translation + r.rotation_matrix.col(axis) * kAxisLengthM;
        if (project(camera, tip, &end))
          cv::line(*bgr, to_point(origin), to_point(end), kAxisColours[axis], thickness + 1, cv::LINE_AA);
      }
    }
  }
  char text[160];
  if (r.detected)
    std::snprintf(text, sizeof text, "score %.3f  t (%.3f, %.3f, %.3f) m  pre %.1f  inf %.1f  post %.1f ms", r.score,
                  r.translation.x(), r.translation.y(), r.translation.z(), r.timing.pre_ms, r.timing.inference_ms,
                  r.timing.post_ms);
  else
    std::snprintf(text, sizeof text, "no detection  pre %.1f  inf %.1f  post %.1f ms", r.timing.pre_ms,
                  r.timing.inference_ms, r.timing.post_ms);
  const double scale = std::max(0.4, bgr->cols / 1600.0);
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  cv::rectangle(*bgr, cv::Rect(0, 0, size.width + 8, size.height + baseline + 8), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(*bgr, text, cv::Point(4, size.height + 4), cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
}

Status write_image(const std::string& path, const cv::Mat& bgr) {
  // Encoded in memory, then written whole under a temporary name and renamed: an interrupted
  // run leaves no undecodable picture under its final name.
  const std::string ext = std::filesystem::path(path).extension().string();
  std::vector<uint8_t> bytes;
  try {
    if (ext.empty() || !cv::imencode(ext, bgr, bytes))
      return io_error("cannot write image '" + path + "' (unknown extension '" + ext + "')");
  } catch (const cv::Exception& e) {
    return io_error("cannot write image '" + path + "': " + e.what());
  }
  return write_file_atomically(path, bytes.data(), bytes.size());
}

}  // namespace egp::overlay

// The pose overlay: the pixels where the axes, joints, box and crop project carry their colours,
// every pixel format converts to the same picture, and the PNG round-trips.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "apps/egopose/pose_overlay.h"

namespace egp::overlay {
namespace {

bool near_colour(const cv::Mat& bgr, cv::Point2d p, const cv::Scalar& c, int radius = 1) {
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const int x = cvRound(p.x) + dx, y = cvRound(p.y) + dy;
      if (x < 0 || y < 0 || x >= bgr.cols || y >= bgr.rows) continue;
      const cv::Vec3b v = bgr.at<cv::Vec3b>(y, x);
      if (std::abs(v[0] - c[0]) < 40 && std::abs(v[1] - c[1]) < 40 && std::abs(v[2] - c[2]) < 40) return true;
    }
  }
  return false;
}

PoseResult hand_made_result() {
  PoseResult r;
  r.detected = true;
  r.score = 0.9f;
  r.translation = Eigen::Vector3d(0.0, 0.0, 0.5);
  r.rotation_matrix = Eigen::Matrix3d::Identity();
  r.crop = CropRect{200, 60, 367};
  const float box[4] = {300, 150, 600, 400};
  std::copy(box, box + 4, r.box_frame);
  // The reported box elsewhere (as in kOriginal with image_scale 0.5): the overlay draws box_frame.
  for (int c = 0; c < 4; ++c) r.box[c] = 2 * box[c];
  // A hand in a plane 0.5 m away, below and left of the drill: joints at x -0.12..-0.04 m.
  for (int j = 0; j < kHandJoints; ++j) {
    const int finger = j == 0 ? 0 : (j - 1) / 4, k = j == 0 ? 0 : (j - 1) % 4 + 1;
    r.hand[3 * j + 0] = static_cast<float>(-0.12 + 0.016 * finger);
    r.hand[3 * j + 1] = static_cast<float>(0.06 + 0.012 * k);
    r.hand[3 * j + 2] = 0.5f;
  }
  return r;
}

TEST_CASE("overlay: axes, joints, box and crop are drawn where they project") {
  const CameraIntrinsics camera{600, 600, 448, 252, 1000};
  cv::Mat bgr(504, 896, CV_8UC3, cv::Scalar(90, 90, 90));
  const PoseResult r = hand_made_result();
  draw_pose(r, camera, &bgr);
  cv::Point2d origin;
  REQUIRE(project(camera, r.translation, &origin));
  CHECK(origin.x == doctest::Approx(448));
  // Each axis: a point 3/4 of the way to its projected tip (X right, Y down, Z away: Z projects to
  // the origin for an identity rotation, so it is checked with a tilted pose below).
  for (int axis = 0; axis < 2; ++axis) {
    cv::Point2d tip;
    REQUIRE(project(camera, r.translation + r.rotation_matrix.col(axis) * kAxisLengthM, &tip));
    const cv::Point2d on_axis = origin + 0.75 * (tip - origin);
    CHECK_MESSAGE(near_colour(bgr, on_axis, kAxisColours[axis]), "axis " << axis << " at " << on_axis);
  }
  for (int j = 0; j < kHandJoints; ++j) {
    cv::Point2d p;
    REQUIRE(project(camera, Eigen::Vector3d(r.hand[3 * j], r.hand[3 * j + 1], r.hand[3 * j + 2]), &p));
    CHECK_MESSAGE(near_colour(bgr, p, kJointColour), "joint " << j << " at " << p);
  }
  // A bone's midpoint (wrist to the index base) has the bone colour.
  CHECK(near_colour(bgr, cv::Point2d(448 + 600 * (-0.12 + 0.008) / 0.5, 252 + 600 * (0.06 + 0.006) / 0.5), kBoneColour, 2));
  CHECK(near_colour(bgr, cv::Point2d(450, 150), kBoxColour));  // top edge of the box
  CHECK(near_colour(bgr, cv::Point2d(200, 300), kCropColour));  // left edge of the crop
  CHECK(near_colour(bgr, cv::Point2d(880, 480), cv::Scalar(90, 90, 90), 0));  // untouched background

  // Tilted 90° about X: the Z axis now points down the image (+y).
  PoseResult tilted = r;
  tilted.rotation_matrix << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  cv::Mat second(504, 896, CV_8UC3, cv::Scalar(90, 90, 90));
  draw_pose(tilted, camera, &second);
  cv::Point2d z_tip;
  REQUIRE(project(camera, tilted.translation + tilted.rotation_matrix.col(2) * kAxisLengthM, &z_tip));
  CHECK(z_tip.y > origin.y + 50);
  CHECK(near_colour(second, origin + 0.75 * (z_tip - origin), kAxisColours[2]));
}

TEST_CASE("overlay: no detection draws the crop and the text only, points behind the camera are skipped") {
  const CameraIntrinsics camera{600, 600, 448, 252, 1000};
  PoseResult r = hand_made_result();
  r.detected = false;
  cv::Mat bgr(504, 896, CV_8UC3, cv::Scalar(90, 90, 90));
  draw_pose(r, camera, &bgr);
  CHECK(near_colour(bgr, cv::Point2d(200, 300), kCropColour));
  CHECK_FALSE(near_colour(bgr, cv::Point2d(450, 150), kBoxColour));
  cv::Point2d p;
  CHECK_FALSE(project(camera, Eigen::Vector3d(0, 0, -0.5), &p));
  CHECK_FALSE(project(camera, Eigen::Vector3d(std::nan(""), 0, 0.5), &p));
}

TEST_CASE("overlay: every pixel format gives the same BGR picture, the PNG round-trips") {
  const int w = 64, h = 32;
  cv::Mat bgr(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(uint8_t(4 * x), uint8_t(8 * y), uint8_t(128));
  cv::Mat rgb, bgra, i420;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  cv::cvtColor(bgr, i420, cv::COLOR_BGR2YUV_I420);
  // NV12 from I420: the same Y plane, then U and V interleaved.
  std::vector<uint8_t> nv12(i420.data, i420.data + w * h);
  for (int k = 0; k < w * h / 4; ++k) {
    nv12.push_back(i420.data[w * h + k]);
    nv12.push_back(i420.data[w * h + w * h / 4 + k]);
  }
  struct Case { PixelFormat format; const uint8_t* data; size_t size; double tolerance; };
  const Case cases[] = {{PixelFormat::kBgr8, bgr.data, bgr.total() * 3, 0},
                        {PixelFormat::kRgb8, rgb.data, rgb.total() * 3, 0},
                        {PixelFormat::kBgra8, bgra.data, bgra.total() * 4, 0},
                        {PixelFormat::kI420, i420.data, i420.total(), 12},
                        {PixelFormat::kNv12, nv12.data(), nv12.size(), 12}};
  for (const Case& c : cases) {
    Frame f;
    REQUIRE(make_frame(c.format, w, h, 0, c.data, c.size, &f).ok());
    cv::Mat out;
    REQUIRE(frame_to_bgr(f, &out).ok());
    REQUIRE(out.size() == bgr.size());
    cv::Mat diff;
    cv::absdiff(out, bgr, diff);
    double worst = 0;
    cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
    CHECK_MESSAGE(worst <= c.tolerance, pixel_format_name(c.format) << ": worst difference " << worst);
  }
  const std::string path = (std::filesystem::temp_directory_path() / "egp_overlay_test.png").string();
  REQUIRE(write_image(path, bgr).ok());
  const cv::Mat back = cv::imread(path, cv::IMREAD_COLOR);
  std::filesystem::remove(path);
  REQUIRE(back.size() == bgr.size());
  CHECK(cv::norm(back, bgr, cv::NORM_INF) == 0);
  CHECK_FALSE(write_image("/nonexistent-dir/x.png", bgr).ok());
}

}  // namespace
}  // namespace egp::overlay

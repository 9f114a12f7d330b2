// Pictures of a pose for a person to check by eye: the camera frame with the crop the network
// saw, the detected box, the drill's pose as projected 3D axes (X red, Y green, Z blue, from R,
// t and the camera), the 21 hand joints as a skeleton, and the score and timing in a corner.
// Drawn with OpenCV imgproc for the CLI; never part of libegopose (the device needs no OpenCV).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "base/status.h"
#include "platform/engine/pose_result.h"
#include "platform/post/camera.h"
#include "platform/pre/frame.h"

namespace egp::overlay {

// Colours (B, G, R), fixed so that tests and people can tell the parts apart.
inline const cv::Scalar kCropColour(255, 0, 255);     // magenta
inline const cv::Scalar kBoxColour(0, 255, 255);      // yellow
inline const cv::Scalar kAxisColours[3] = {cv::Scalar(0, 0, 255), cv::Scalar(0, 255, 0), cv::Scalar(255, 0, 0)};
inline const cv::Scalar kJointColour(0, 128, 255);    // orange
inline const cv::Scalar kBoneColour(255, 255, 0);     // cyan
constexpr double kAxisLengthM = 0.1;                  // drawn axes are 100 mm long

// The frame as 8-bit BGR (any pixel format, any strides).
Status frame_to_bgr(const Frame& frame, cv::Mat* bgr_out);

// Pinhole projection with the camera the pose was decoded with; false behind the camera.
bool project(const CameraIntrinsics& camera, const Eigen::Vector3d& point_m, cv::Point2d* pixel_out);

// The hand skeleton: (parent, child) joint pairs, wrist 0, then 4 joints per finger.
const std::vector<std::pair<int, int>>& hand_bones();

// Draws everything listed above onto `bgr` (the frame the result came from).
void draw_pose(const PoseResult& result, const CameraIntrinsics& camera, cv::Mat* bgr);

// PNG (or JPEG, by the extension) through OpenCV imgcodecs, written whole through a temporary
// name (base/write_file.h); the error names the path.
Status write_image(const std::string& path, const cv::Mat& bgr);

}  // namespace egp::overlay

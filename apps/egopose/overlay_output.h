// The CLI's pictures: a PNG/JPEG of a frame with its pose drawn on it (pose_overlay.h), and
// reading PNG/JPEG camera frames. With OpenCV (the workstation CLI); a build without it says so.
#pragma once

#include <string>
#include <vector>

#include "base/status.h"
#include "platform/engine/pose_result.h"
#include "platform/post/camera.h"
#include "platform/pre/frame.h"

namespace egp::cli {

// Whether this egopose can draw overlays and read image files.
bool have_pictures();

// Draws `result` on `frame` (projected with `camera`) and writes it to `path` (.png or .jpg).
Status write_overlay(const std::string& path, const Frame& frame, const PoseResult& result,
                     const CameraIntrinsics& camera);

// Decodes a PNG or JPEG file into packed BGR pixels and a Frame pointing at them.
Status read_image_frame(const std::string& path, std::vector<uint8_t>* pixels, Frame* frame);

// True for names ending in .png, .jpg or .jpeg (any case).
bool is_image_file_name(const std::string& path);

}  // namespace egp::cli

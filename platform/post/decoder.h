// Post-processing: the five raw heads -> detections with a 6DoF drill pose and 21 hand joints
// (docs/network.md, "Decoding").
//
//  1. Candidates: anchors whose score is finite and > score_threshold (NaN never passes) and
//     whose 73 raw values (box 4, rotation 3, translation 3, hand 63) are all finite. A
//     non-finite candidate is skipped as if it were absent.
//  2. Order: score descending, anchor index ascending on ties.
//  3. Boxes: (ty, tx, th, tw) against anchor (x1, y1, x2, y2): cx = cxa + tx·wa,
//     cy = cya + ty·ha, w = e^tw·wa, h = e^th·ha, then (cx ∓ w/2, cy ∓ h/2) clipped to
//     [0, S-1] (a NaN coordinate clips to 0). Double precision.
//  4. Greedy NMS on the clipped boxes: a candidate is dropped when its IoU with an already kept
//     one is > nms_iou; stop after max_detections are kept. IoU = inter / (area_a + area_b -
//     inter), 0 when the union is 0.
//  5. For each kept detection: rotation = raw·π as a Rodrigues vector (rad) and its matrix;
//     translation from the centre point and depth (camera.h), in metres; hand joints mapped by
//     DecodeParams (camera.h), in metres; the box mapped to frame pixels (box_frame) and as
//     the mode reports it (box: divided by DecodeParams::box_scale, see camera.h).
// decode() never allocates after create() and never logs.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "base/status.h"
#include "platform/post/anchors.h"
#include "platform/post/camera.h"

namespace egp {

constexpr int kHandJoints = 21;
constexpr int kHandValues = 3 * kHandJoints;

// The default detection threshold of the engine, the C API, the C# binding and the CLI: chosen
// on the shipped model's precision-recall curve (docs/syndrill.md, "Choosing the threshold").
constexpr float kDefaultScoreThreshold = 0.79f;

struct PostOptions {
  float score_threshold = kDefaultScoreThreshold;
  float nms_iou = 0.5f;
  int max_detections = 10;
  DecodeMode mode = DecodeMode::kConsistent;
};

Status check_post_options(const PostOptions& options);

// Row-major [N, K] views of the five heads (the runtime's (1, N, K) outputs).
struct RawOutputs {
  const float* regression = nullptr;      // N x 4: ty, tx, th, tw
  const float* classification = nullptr;  // N x 1: sigmoid score
  const float* rotation = nullptr;        // N x 3: Rodrigues / π
  const float* translation = nullptr;     // N x 3: dx, dy (stride units), tz (m before tz_scale)
  const float* hand = nullptr;            // N x 63: 21 joints x (x, y, z), metres
  size_t count = 0;
};

struct Detection {
  int anchor = -1;
  float score = 0;
  float box_input[4] = {};  // x1, y1, x2, y2 in network input pixels (clipped)
  float box[4] = {};        // the reported box: box_input / box_scale + the crop offset (camera.h)
  float box_frame[4] = {};  // the same box in frame pixels, for tracking (= box in kConsistent)
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();         // Rodrigues vector, rad
  Eigen::Matrix3d rotation_matrix = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();      // metres
  float hand[kHandValues] = {};                               // metres, joint-major
};

// R = exp([r]x): identity-safe for tiny angles.
Eigen::Matrix3d rodrigues_to_matrix(const Eigen::Vector3d& r);
// The inverse: the rotation vector of a rotation matrix, angle in [0, π].
Eigen::Vector3d matrix_to_rodrigues(const Eigen::Matrix3d& m);

class PoseDecoder {
 public:
  static Status create(int input_size, const PostOptions& options, std::unique_ptr<PoseDecoder>* out);

  Status set_options(const PostOptions& options);
  const PostOptions& options() const { return options_; }
  const AnchorSet& anchors() const { return anchors_; }

  // Decodes into `out` (cleared; best first). raw.count must equal the anchor count.
  Status decode(const RawOutputs& raw, const DecodeParams& params, std::vector<Detection>* out);

 private:
  PoseDecoder() = default;

  PostOptions options_;
  AnchorSet anchors_;
  std::vector<int> candidates_;     // capacity N
  std::vector<double> kept_boxes_;  // capacity 4·max_detections
};

}  // namespace egp

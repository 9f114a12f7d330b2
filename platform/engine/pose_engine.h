// PoseEngine: one camera frame in, one drill pose (+ hand) out, synchronously:
//   frame --Preprocessor--> session input --Session::run--> 5 heads --PoseDecoder--> detections
//   --CropTracker (next crop) / PoseFilter (One-Euro)--> PoseResult.
//
// create() loads and checks the model (phase 1), plans the session with only the five heads
// requested, checks that their names and shapes are what the decoder needs for the input's
// anchors, and generates the anchors. estimate() validates the frame, then runs the three stages;
// after the first frame of the largest crop it does not allocate. One engine runs one frame at a
// time and is not thread-safe; AsyncPoseEngine adds a worker thread.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "base/status.h"
#include "platform/engine/pose_result.h"
#include "platform/post/camera.h"
#include "platform/post/decoder.h"
#include "platform/pre/frame.h"
#include "platform/pre/preprocess.h"
#include "platform/tracking/crop_tracker.h"
#include "platform/tracking/one_euro_filter.h"
#include "runtime/model.h"
#include "runtime/session.h"

namespace egp {

struct EngineOptions {
  int threads = 0;           // session threads, 0 = one per available core; fixed at create
  Precision precision = Precision::kAuto;  // session arithmetic (runtime/precision.h); fixed at create
  PostOptions post;          // threshold, NMS, decode mode
  int crop_size = 0;         // square crop side in frame pixels; 0 = automatic (see base_crop)
  TrackingOptions tracking;  // crop follows the drill (on by default)
  OneEuroOptions filter;     // temporal filter on the pose (off by default)
};

Status check_engine_options(const EngineOptions& options);

// The five outputs post-processing reads, and their per-anchor widths.
constexpr int kPoseHeadCount = 5;
extern const char* const kPoseHeadNames[kPoseHeadCount];  // regression classification rotation translation_raw hand
extern const int kPoseHeadWidths[kPoseHeadCount];         // 4 1 3 3 63

class PoseEngine {
 public:
  static Status create_from_file(const std::string& path, const EngineOptions& options, std::unique_ptr<PoseEngine>* out);
  // Copies the bytes; the buffer may be freed afterwards.
  static Status create_from_buffer(const void* data, size_t size, const EngineOptions& options,
                                   std::unique_ptr<PoseEngine>* out);
  static Status create(std::unique_ptr<Model> model, const EngineOptions& options, std::unique_ptr<PoseEngine>* out);
  ~PoseEngine();
  PoseEngine(const PoseEngine&) = delete;
  PoseEngine& operator=(const PoseEngine&) = delete;

  // Everything but `threads` may change between frames (threads must stay as created).
  Status set_options(const EngineOptions& options);
  const EngineOptions& options() const { return options_; }

  // The real camera (kConsistent). Until set, the HoloLens 2 PV camera at 896x504 is assumed,
  // scaled to the frame when the frame has another size.
  Status set_camera(const CameraIntrinsics& camera);
  // The 6-vector kOriginal decodes with (default: camera_params.txt, 480 480 128 128 1000 1).
  Status set_original_camera(const CameraParams& params);
  // The camera kConsistent uses for a frame of this size.
  CameraIntrinsics camera_for(int width, int height) const;

  int input_size() const { return input_size_; }
  // What the session computes in (EngineOptions::precision resolved): kFp32 or kFp16.
  Precision precision_in_use() const { return session_->precision(); }
  size_t anchor_count() const { return decoder_->anchors().count; }
  // The crop without tracking: options.crop_size, or automatically the focal-matched side
  // (kConsistent: S·f/f_train, 367 px for the HL2 PV camera at S = 256) or S (kOriginal, the
  // original's native-resolution centre crop); centred, and clamped to the frame.
  CropRect base_crop(int width, int height) const;

  Status estimate(const Frame& frame, PoseResult* out);
  // All detections of the last estimate(), best first.
  const std::vector<Detection>& detections() const { return detections_; }
  // Forgets the track and the filter state.
  void reset();

 private:
  PoseEngine() = default;
  int base_crop_side(const CameraIntrinsics& camera) const;

  std::unique_ptr<Model> model_;
  std::unique_ptr<Session> session_;
  std::unique_ptr<PoseDecoder> decoder_;
  Preprocessor pre_;
  CropTracker tracker_;
  PoseFilter filter_;
  EngineOptions options_;
  CameraIntrinsics camera_;
  bool camera_set_ = false;
  CameraParams original_;
  RawOutputs raw_;
  int input_size_ = 0;
  float* input_ = nullptr;
  std::vector<Detection> detections_;
  uint64_t frames_ = 0;
  int last_width_ = 0, last_height_ = 0;
};

}  // namespace egp

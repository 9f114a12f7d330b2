#include "apps/egopose/demo_sequence.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "apps/egopose/commands.h"
#include "apps/egopose/median.h"
#include "apps/egopose/overlay_output.h"
#include "base/read_file.h"
#include "platform/post/box_iou.h"

namespace egp::cli {
namespace {

constexpr int kWidth = 896, kHeight = 504;  // the HoloLens 2 PV mode the sequence is rendered in
constexpr double kFps = 30.0;
constexpr double kPi = 3.14159265358979323846;

struct TruthFrame {
  std::string file;
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  double hand[kHandValues];
  double box[4];           // the drill's box clipped to the frame, x1 y1 x2 y2 pixels
  double visible_fraction;  // of its full box inside the frame
};

Status read_truth(const std::string& dir, std::vector<TruthFrame>* out) {
  const std::string path = dir + "/truth.txt";
  std::ifstream in(path);
  if (!in) return io_error("cannot open '" + path + "' (make it with tools/syndrill/make_dataset.py --split sequence --raw)");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    std::istringstream s(line);
    TruthFrame f;
    s >> f.file;
    for (int i = 0; i < 9; ++i) s >> f.R(i / 3, i % 3);
    for (int i = 0; i < 3; ++i) s >> f.t(i);
    for (double& v : f.hand) s >> v;
    for (double& v : f.box) s >> v;
    s >> f.visible_fraction;
    std::string extra;
    if (s.fail() || (s >> extra))
      return invalid_argument(path + " line " + std::to_string(number) +
                              ": expected a file name and 80 numbers (R 9, t 3, hand 63, box 4, visible fraction 1; "
                              "a truth.txt without the box is older: remake it with tools/syndrill/make_dataset.py)");
    out->push_back(f);
  }
  if (out->empty()) return invalid_argument(path + " has no frames");
  return Status();
}

Status read_frame(const std::string& path, std::vector<uint8_t>* pixels) {
  const size_t need = static_cast<size_t>(kWidth) * kHeight * 3;
  EGP_RETURN_IF_ERROR(read_regular_file(path, need, "frame file", pixels));
  if (pixels->size() != need)
    return invalid_argument(path + " has " + std::to_string(pixels->size()) + " bytes; a 896x504 RGB frame has " +
                            std::to_string(need));
  return Status();
}

struct Errors {
  double rotation_deg, translation_mm, hand_mm;
};

Errors pose_errors(const PoseResult& r, const TruthFrame& truth) {
  const double c = std::clamp(((r.rotation_matrix * truth.R.transpose()).trace() - 1.0) / 2.0, -1.0, 1.0);
  double hand = 0;
  for (int j = 0; j < kHandJoints; ++j) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += std::pow(r.hand[3 * j + k] - truth.hand[3 * j + k], 2);
    hand += std::sqrt(d2);
  }
  return {std::acos(c) * 180.0 / kPi, 1000.0 * (r.translation - truth.t).norm(), 1000.0 * hand / kHandJoints};
}

// tools/syndrill/metrics.py's rule: a detection is on the drill when its box has IoU >= 0.5 with
// the drill's box; any other detection is a false one.
constexpr double kDetectionIou = 0.5;

// True when the drill's origin projects inside the frame (the HoloLens 2 PV intrinsics).
bool in_view(const TruthFrame& truth) {
  const CameraIntrinsics c = hololens2_pv_camera();
  const double u = c.fx * truth.t(0) / truth.t(2) + c.cx, v = c.fy * truth.t(1) / truth.t(2) + c.cy;
  return truth.t(2) > 0 && u >= 0 && u < kWidth && v >= 0 && v < kHeight;
}

Status run_pass(const std::string& model_path, const std::string& dir, const std::vector<TruthFrame>& truth,
                EngineOptions options, bool tracking, const std::string& overlay_dir) {
  options.tracking.enabled = tracking;
  std::unique_ptr<PoseEngine> engine;
  EGP_RETURN_IF_ERROR(PoseEngine::create_from_file(model_path, options, &engine));
  std::printf("-- tracking crop %s --\n", tracking ? "on" : "off (centre crop)");
  std::vector<uint8_t> pixels;
  std::vector<double> rot, trans, hand, total_ms;
  int visible = 0, detected = 0, found_away = 0, false_detections = 0;
  double away_min = 1, away_max = 0;
  for (size_t f = 0; f < truth.size(); ++f) {
    EGP_RETURN_IF_ERROR(read_frame(dir + "/" + truth[f].file, &pixels));
    Frame frame;
    EGP_RETURN_IF_ERROR(make_frame(PixelFormat::kRgb8, kWidth, kHeight, 0, pixels.data(), pixels.size(), &frame));
    frame.timestamp_ns = static_cast<int64_t>(std::llround(f / kFps * 1e9));
    PoseResult r;
    EGP_RETURN_IF_ERROR(engine->estimate(frame, &r));
    if (!overlay_dir.empty()) {
      const std::string path = overlay_dir + "/tracking_" + (tracking ? "on_" : "off_") +
                               std::to_string(1000 + f).substr(1) + ".png";
      EGP_RETURN_IF_ERROR(write_overlay(path, frame, r, engine->camera_for(kWidth, kHeight)));
    }
    const TruthFrame& t = truth[f];
    const bool view = in_view(t);
    visible += view;
    if (!view) {
      away_min = std::min(away_min, t.visible_fraction);
      away_max = std::max(away_max, t.visible_fraction);
    }
    total_ms.push_back(r.timing.pre_ms + r.timing.inference_ms + r.timing.post_ms);
    const int shown = static_cast<int>(std::lround(100 * t.visible_fraction));
    if (!r.detected) {
      std::printf("frame %3zu  %-8s %3d %%  no detection                                       crop %d@(%3d,%3d)\n", f,
                  view ? "in view" : "away", shown, r.crop.size, r.crop.x, r.crop.y);
      continue;
    }
    const double iou = box_iou(r.box_frame, t.box);
    const bool on_drill = iou >= kDetectionIou;
    false_detections += !on_drill;
    const Errors e = pose_errors(r, t);
    // The IoU is shown rounded down, so a "0.50" is never a false one.
    std::printf("frame %3zu  %-8s %3d %%  score %.3f  t [%6.3f %6.3f %6.3f] m  error: rot %5.1f deg  t %6.1f mm  "
                "hand %6.1f mm  IoU %.2f%s  crop %d@(%3d,%3d)\n",
                f, view ? "in view" : "away", shown, r.score, r.translation[0], r.translation[1], r.translation[2],
                e.rotation_deg, e.translation_mm, e.hand_mm, std::floor(100 * iou) / 100, on_drill ? "" : " (false)",
                r.crop.size, r.crop.x, r.crop.y);
    if (!on_drill) continue;
    if (!view) {
      ++found_away;
      continue;
    }
    ++detected;
    rot.push_back(e.rotation_deg);
    trans.push_back(e.translation_mm);
    hand.push_back(e.hand_mm);
  }
  // A box beside the drill is a phantom a guidance display would draw: counted beside the misses,
  // since a model that always fires would otherwise look perfect here. An "away" frame still shows
  // part of the drill (the sequence never leaves it wholly out), so a detection on that part is
  // counted as found, not as false.
  const int away = static_cast<int>(truth.size()) - visible;
  std::printf("summary (tracking %s): %zu frames, drill in view in %d, detected in %d of those (%d missed); "
              "away (origin outside the frame, %.0f-%.0f %% of its box inside) in %d, the drill found on %d of those; "
              "false detections (box IoU < %.1f with the drill's) on %d of the %zu frames; median error over the "
              "detections in view: rotation %.1f deg, translation %.1f mm, hand %.1f mm; median %.1f ms per frame\n",
              tracking ? "on" : "off", truth.size(), visible, detected, visible - detected,
              away ? 100 * away_min : 0.0, away ? 100 * away_max : 0.0, away, found_away, kDetectionIou,
              false_detections, truth.size(), median(rot, NAN), median(trans, NAN), median(hand, NAN),
              median(total_ms, NAN));
  return Status();
}

}  // namespace

int run_truth_sequence(const std::string& model_path, const std::string& dir, const EngineOptions& options,
                       int frames, const std::string& overlay_dir) {
  std::vector<TruthFrame> truth;
  Status st = read_truth(dir, &truth);
  if (st.ok() && static_cast<int>(truth.size()) > frames) truth.resize(static_cast<size_t>(frames));
  std::printf("egopose demo: %s on %zu rendered 896x504 frames with ground truth (%s), HoloLens 2 PV intrinsics, "
              "consistent decoding\n", model_path.c_str(), truth.size(), dir.c_str());
  if (st.ok()) st = run_pass(model_path, dir, truth, options, true, overlay_dir);
  if (st.ok()) st = run_pass(model_path, dir, truth, options, false, overlay_dir);
  if (!st.ok()) return report_failure("demo", st.to_string().c_str());
  return 0;
}

}  // namespace egp::cli

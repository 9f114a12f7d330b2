// egopose demo [--model-dir D] [--threads N] [--precision P] [--frames F] [--async] [--sequence DIR] [--overlay-dir OUT]
//
// With --sequence DIR: the rendered synthetic sequence with ground truth in DIR (tools/demo.sh
// makes it), errors per frame and in the summary, tracking crop on and off (demo_sequence.h).
// Without it:
// The bundled default model (D/egopose_default.egp, made by tools/make_default_model.sh) on a
// bundled sample sequence that is generated here, deterministically: 896x504 NV12 frames (the
// HoloLens 2 PV camera mode) of a textured background with a moving, rotating, striped blob
// that sweeps out of the frame centre. Every frame goes through the whole pipeline (pre-
// processing, inference, decoding, tracking crop); the demo prints each frame's pose and stage
// timings and a summary: median latency per stage, the achieved pose rate, and the comparison
// with the original's 199 ms streamed round trip and its ~1.1 s on-device run.
// --async feeds the frames at 30 fps into the latest-frame-wins worker instead, and reports
// processed and dropped frames.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "apps/egopose/cli_args.h"
#include "apps/egopose/commands.h"
#include "apps/egopose/demo_sequence.h"
#include "apps/egopose/median.h"
#include "apps/egopose/overlay_output.h"
#include "platform/engine/async_pose_engine.h"
#include "platform/engine/pose_engine.h"

#ifndef EGP_DEFAULT_MODEL_DIR
#define EGP_DEFAULT_MODEL_DIR "models"
#endif

namespace egp::cli {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kWidth = 896, kHeight = 504;
constexpr const char* kTrainedModel = "egopose_syndrill.egp";
constexpr double kFps = 30.0;
constexpr double kOriginalStreamedMs = 199.0;  // the paper's streamed round trip
constexpr double kOriginalOnDeviceMs = 1100.0;  // the ~1.1 s on-device figure

// The sample sequence: frame f of a deterministic scene, written as NV12 into `nv12`.
class SampleSequence {
 public:
  SampleSequence() : nv12_(static_cast<size_t>(kWidth) * kHeight * 3 / 2) {}

  const Frame& frame(int f) {
    const double t = f / kFps;
    // The blob's path: a Lissajous curve that reaches the frame's edges, so a centre crop loses it.
    const double cx = kWidth / 2.0 + 300.0 * std::sin(0.9 * t);
    const double cy = kHeight / 2.0 + 140.0 * std::sin(1.7 * t + 0.5);
    const double angle = 0.6 * t;
    const double ca = std::cos(angle), sa = std::sin(angle);
    uint8_t* y_plane = nv12_.data();
    uint8_t* uv_plane = y_plane + static_cast<size_t>(kWidth) * kHeight;
    for (int y = 0; y < kHeight; ++y) {
      uint8_t* row = y_plane + static_cast<size_t>(y) * kWidth;
      for (int x = 0; x < kWidth; ++x) {
        // Background: a low-contrast texture that drifts slowly (the head moves a little).
        const double bx = x + 3.0 * t, by = y + 1.5 * t;
        double v = 70.0 + 25.0 * std::sin(bx / 37.0) * std::cos(by / 23.0) + static_cast<double>(((x * 7 + y * 13) & 15));
        // The blob: an ellipse 110 x 34 px with stripes along its axis.
        const double dx = x - cx, dy = y - cy;
        const double u = dx * ca + dy * sa, w = -dx * sa + dy * ca;
        const double e = (u * u) / (110.0 * 110.0) + (w * w) / (34.0 * 34.0);
        if (e < 1.0) v = 150.0 + 60.0 * std::sin(u / 5.0) * (1.0 - e);
        row[x] = static_cast<uint8_t>(std::clamp(v, 16.0, 235.0));
      }
    }
    for (int y = 0; y < kHeight / 2; ++y) {
      uint8_t* row = uv_plane + static_cast<size_t>(y) * kWidth;
      for (int x = 0; x < kWidth / 2; ++x) {
        const double dx = 2 * x - cx, dy = 2 * y - cy;
        const double u = dx * ca + dy * sa, w = -dx * sa + dy * ca;
        const bool blob = (u * u) / (110.0 * 110.0) + (w * w) / (34.0 * 34.0) < 1.0;
        row[2 * x] = static_cast<uint8_t>(blob ? 90 : 124 + (x % 9));        // U
        row[2 * x + 1] = static_cast<uint8_t>(blob ? 170 : 130 - (y % 7));  // V: orange blob
      }
    }
    (void)make_frame(PixelFormat::kNv12, kWidth, kHeight, 0, nv12_.data(), nv12_.size(), &frame_);
    frame_.timestamp_ns = static_cast<int64_t>(std::llround(t * 1e9));
    return frame_;
  }

 private:
  std::vector<uint8_t> nv12_;
  Frame frame_;
};

void print_frame(int f, const PoseResult& r) {
  if (r.detected) {
    std::printf("frame %3d  score %.4f  r [%7.3f %7.3f %7.3f] rad  t [%7.3f %7.3f %7.3f] m  crop %d@(%3d,%3d)  "
                "pre %5.2f  inference %7.2f  post %5.2f ms\n",
                f, r.score, r.rotation[0], r.rotation[1], r.rotation[2], r.translation[0], r.translation[1],
                r.translation[2], r.crop.size, r.crop.x, r.crop.y, r.timing.pre_ms, r.timing.inference_ms,
                r.timing.post_ms);
  } else {
    std::printf("frame %3d  no detection (message: zeros)                                                   crop "
                "%d@(%3d,%3d)  pre %5.2f  inference %7.2f  post %5.2f ms\n",
                f, r.crop.size, r.crop.x, r.crop.y, r.timing.pre_ms, r.timing.inference_ms, r.timing.post_ms);
  }
}

void print_comparison(double per_pose_ms) {
  std::printf("  vs the original: %.0f ms streamed round trip -> %.1fx faster; ~%.0f ms on-device -> %.0fx faster\n",
              kOriginalStreamedMs, kOriginalStreamedMs / per_pose_ms, kOriginalOnDeviceMs,
              kOriginalOnDeviceMs / per_pose_ms);
}

int run_sync(PoseEngine& engine, int frames, const std::string& overlay_dir) {
  SampleSequence seq;
  std::vector<double> pre, inference, post, total;
  int detected = 0, off_centre = 0;
  const CropRect centre = engine.base_crop(kWidth, kHeight);
  double busy_ms = 0;
  for (int f = 0; f < frames; ++f) {
    const Frame& frame = seq.frame(f);
    PoseResult r;
    const auto t0 = Clock::now();
    const Status st = engine.estimate(frame, &r);
    busy_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (!st.ok()) return report_failure("demo", st.to_string().c_str());
    if (!overlay_dir.empty()) {
      const std::string path = overlay_dir + "/frame_" + std::to_string(1000 + f).substr(1) + ".png";
      if (Status w = write_overlay(path, frame, r, engine.camera_for(kWidth, kHeight)); !w.ok())
        return report_failure("demo", w.to_string().c_str());
    }
    print_frame(f, r);
    pre.push_back(r.timing.pre_ms);
    inference.push_back(r.timing.inference_ms);
    post.push_back(r.timing.post_ms);
    total.push_back(r.timing.pre_ms + r.timing.inference_ms + r.timing.post_ms);
    detected += r.detected;
    off_centre += r.crop.x != centre.x || r.crop.y != centre.y;
  }
  const double med_total = median(total);
  std::printf("summary: %d frames of %dx%d NV12, %d detected, tracking crop off-centre in %d\n", frames, kWidth, kHeight,
              detected, off_centre);
  std::printf("  median per stage: pre %.2f ms, inference %.2f ms, post %.2f ms; total %.2f ms\n", median(pre),
              median(inference), median(post), med_total);
  std::printf("  achieved pose rate: %.1f poses/s (median latency), %.1f poses/s over the run (%.0f ms busy)\n",
              1000.0 / med_total, 1000.0 * frames / busy_ms, busy_ms);
  print_comparison(med_total);
  return 0;
}

int run_async(std::unique_ptr<PoseEngine> engine, int frames) {
  AsyncPoseEngine async(std::move(engine));
  SampleSequence seq;
  std::vector<double> pre, inference, post, total;
  uint64_t last_printed = 0;
  const auto start = Clock::now();
  for (int f = 0; f < frames; ++f) {
    const Frame& frame = seq.frame(f);  // generated off the clock: the camera delivers it
    std::this_thread::sleep_until(start + std::chrono::microseconds(static_cast<int64_t>(f * 1e6 / kFps)));
    const Status st = async.submit(frame);
    if (!st.ok()) return report_failure("demo", st.to_string().c_str());
    PoseResult r;
    if (async.latest_result(&r) && r.frame_id != last_printed) {
      last_printed = r.frame_id;
      print_frame(static_cast<int>(r.frame_id) - 1, r);
      pre.push_back(r.timing.pre_ms);
      inference.push_back(r.timing.inference_ms);
      post.push_back(r.timing.post_ms);
      total.push_back(r.timing.pre_ms + r.timing.inference_ms + r.timing.post_ms);
    }
  }
  async.wait_idle(600000);
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  const AsyncStats s = async.stats();
  if (!async.last_error().ok()) return report_failure("demo", async.last_error().to_string().c_str());
  std::printf("summary (async, camera at %.0f fps): %llu frames submitted, %llu processed, %llu dropped (latest frame wins)\n",
              kFps, static_cast<unsigned long long>(s.submitted), static_cast<unsigned long long>(s.processed),
              static_cast<unsigned long long>(s.dropped));
  std::printf("  median per stage (printed results): pre %.2f ms, inference %.2f ms, post %.2f ms; total %.2f ms\n",
              median(pre), median(inference), median(post), median(total));
  std::printf("  achieved pose rate: %.1f poses/s over %.2f s\n", s.processed / elapsed_s, elapsed_s);
  if (!total.empty()) print_comparison(median(total));
  return 0;
}

}  // namespace

const CommandSpec kDemoSpec = {
    "demo", "egopose demo [--model-dir D] [--threads N] [--precision P] [--frames F] [--async] [--sequence DIR]\n"
    "                    [--overlay-dir OUT] [--score-threshold T]",
    "Runs the bundled model (models/egopose_syndrill.egp when tools/make_default_model.sh has copied it\n"
    "into the model folder, else the seeded stand-in egopose_default.egp) on a camera sequence and prints\n"
    "the pose per frame and a summary.\n\n"
    "  --model-dir D     where the bundled models are (default: the build's models folder)\n"
    "  --threads N       0 (default): one per available core\n"
    "  --precision P     auto (default: fp16 where the CPU has FP16 arithmetic and the weights are\n"
    "                    fp16), fp32 or fp16 (fails on a CPU without FP16 arithmetic)\n"
    "  --frames F        how many frames (default 30)\n"
    "  --async           the asynchronous engine, fed at 30 fps (the newest frame wins)\n"
    "  --sequence DIR    a rendered sequence with ground truth (tools/syndrill/make_dataset.py --split\n"
    "                    sequence --raw): errors against the truth, tracking crop on and then off\n"
    "  --overlay-dir OUT one PNG per frame with the crop, box, pose axes and hand drawn on it\n"
    "                    (OUT/frame_NNN.png; with --sequence OUT/tracking_on|off_NNN.png)\n"
    "  --score-threshold T  report a drill only when its score is >= T, in [0, 1) (default: the\n"
    "                    engine's)\n\n"
    "Exit codes: 0 ok, 1 error (the message names the file or value), 2 wrong command line.\n",
    {"model-dir", "frames", "threads", "sequence", "overlay-dir", "precision", "score-threshold"},
    {"async"}};

int demo_command(int argc, char** argv) {
  Args args;
  if (const int code = parse_command_line(kDemoSpec, argc, argv, &args); code >= 0) return code;
  int frames = 30, threads = 0;
  Status st = args.get_int("frames", 30, 1, 100000, &frames);
  if (st.ok()) st = args.get_int("threads", 0, 0, kMaxSessionThreads, &threads);
  Precision precision = Precision::kAuto;
  if (st.ok()) st = precision_option(args, &precision);
  if (!st.ok()) return usage_error(kDemoSpec, st.message());
  if (!args.positional().empty()) return usage_error(kDemoSpec, "takes no positional argument, got '" + args.positional()[0] + "'");
  const std::string overlay_dir = args.get("overlay-dir");
  if (!overlay_dir.empty()) {
    if (!have_pictures()) return report_failure("demo", "--overlay-dir: this egopose was built without OpenCV");
    if (args.has("async")) return usage_error(kDemoSpec, "--overlay-dir draws the synchronous run; leave out --async");
    std::error_code ec;
    std::filesystem::create_directories(overlay_dir, ec);
    if (ec) return report_failure("demo", ("cannot create '" + overlay_dir + "': " + ec.message()).c_str());
  }
  // The trained model (models/egopose_syndrill.egp, copied by tools/make_default_model.sh) when
  // present, else the seeded stand-in.
  const std::string dir = args.get("model-dir", EGP_DEFAULT_MODEL_DIR);
  const bool trained = static_cast<bool>(std::ifstream(dir + "/" + kTrainedModel));
  const std::string model_path = dir + "/" + (trained ? kTrainedModel : "egopose_default.egp");

  EngineOptions options;
  options.threads = threads;
  options.precision = precision;
  if (const Status threshold = score_threshold_option(args, &options); !threshold.ok())
    return usage_error(kDemoSpec, threshold.message());
  if (args.has("sequence")) return run_truth_sequence(model_path, args.get("sequence"), options, frames, overlay_dir);
  std::unique_ptr<PoseEngine> engine;
  st = PoseEngine::create_from_file(model_path, options, &engine);
  if (!st.ok()) {
    std::fprintf(stderr, "egopose demo: %s\n(the demo model is made by tools/make_default_model.sh, which tools/demo.sh runs)\n",
                 st.to_string().c_str());
    return 1;
  }
  const CropRect crop = engine->base_crop(kWidth, kHeight);
  std::printf("egopose demo: %s (%dx%d input, %zu anchors), %d thread(s), %s, %d generated %dx%d NV12 frames%s\n",
              model_path.c_str(), engine->input_size(), engine->input_size(), engine->anchor_count(), effective_threads(threads),
              precision_name(engine->precision_in_use()), frames,
              kWidth, kHeight, args.has("async") ? ", async at 30 fps" : "");
  std::printf("camera: HoloLens 2 PV intrinsics; crop %d px (focal-matched), tracking on, consistent decoding\n", crop.size);
  if (!trained) std::printf("(seeded stand-in weights: the poses mean nothing; %s is the trained model)\n", kTrainedModel);
  return args.has("async") ? run_async(std::move(engine), frames) : run_sync(*engine, frames, overlay_dir);
}

}  // namespace egp::cli

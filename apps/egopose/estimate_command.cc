// egopose estimate MODEL.egp --frame FILE [--format auto|png|jpeg|nv12|i420|bgra|bgr|rgb] [--width W
//                  --height H] [--stride S] [--camera FILE] [--original] [--crop N] [--json]
//                  [--threads N] [--precision P] [--overlay OUT.png]
//
// One camera frame, a PNG/JPEG image or a raw file (planes back to back, as make_frame()
// describes), through the whole pipeline; prints the pose as text or JSON, and with --overlay
// draws it on the frame. The camera file is the original's
// camera_params.txt form (fx fy px py tz_scale image_scale on one line) or fx fy cx cy: with
// the default consistent decoding it is the real camera at the frame's resolution; with
// --original it is the 6-vector the original decoding uses verbatim.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/egopose/cli_args.h"
#include "apps/egopose/commands.h"
#include "apps/egopose/overlay_output.h"
#include "base/read_file.h"
#include "platform/engine/pose_engine.h"

namespace egp::cli {
namespace {

const CommandSpec kEstimateSpec = {
    "estimate",
    "egopose estimate MODEL.egp --frame FILE [--format F] [--width W --height H] [--stride S] [--camera FILE]\n"
    "                [--original] [--crop N] [--score-threshold T] [--json] [--threads N] [--precision P]\n"
    "                [--overlay OUT.png]",
    "Runs one camera frame through the whole pipeline (crop, resize, network, decoding, tracking) and\n"
    "prints the drill's pose and the hand joints.\n\n"
    "  --frame FILE     a PNG or JPEG image, or a raw frame: planes back to back (NV12: Y then UV;\n"
    "                   I420: Y, U, V; packed BGRA/BGR/RGB rows)\n"
    "  --format F       auto (default: png/jpeg by the file name, else raw needs a format), png, jpeg,\n"
    "                   nv12, i420, bgra, bgr, rgb\n"
    "  --width/--height the raw frame's size (images carry their own)\n"
    "  --stride S       bytes per luma/packed row of a raw frame (default: tightly packed)\n"
    "  --camera FILE    fx fy cx cy [tz_scale image_scale] of the real camera at the frame's size\n"
    "                   (default: the HoloLens 2 PV camera, scaled); with --original the 6-vector\n"
    "                   fx fy px py tz_scale image_scale that the original decoding uses verbatim\n"
    "                   (it divides the box and the drill's centre point by image_scale)\n"
    "  --original       the original workstation decoding (centre crop of S, training camera)\n"
    "  --crop N         square crop side in frame pixels (default: focal-matched)\n"
    "  --score-threshold T  report a drill only when its score is >= T, in [0, 1) (default: the\n"
    "                   engine's, chosen from the shipped model's precision-recall curve)\n"
    "  --json           one JSON object: score, rotation (rad), translation (m), box (px), hand (m),\n"
    "                   crop, timing_ms, the 24-byte message in hex\n"
    "  --threads N      0 (default): one per available core\n"
    "  --precision P    auto (default: fp16 where the CPU has FP16 arithmetic and the weights are\n"
    "                   fp16), fp32 or fp16 (fails on a CPU without FP16 arithmetic)\n"
    "  --overlay OUT    also write the frame with the crop, box, pose axes (X red, Y green, Z blue,\n"
    "                   100 mm) and hand skeleton drawn on it, as PNG (or JPEG by the name)\n\n"
    "Exit codes: 0 ok, 1 error (the message names the file or value), 2 wrong command line.\n",
    {"frame", "format", "width", "height", "stride", "camera", "threads", "crop", "overlay", "precision", "score-threshold"},
    {"json", "original"}};

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string vec(const double* v, int n) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}

void print_json(const PoseResult& r) {
  const double rot[3] = {r.rotation[0], r.rotation[1], r.rotation[2]};
  const double t[3] = {r.translation[0], r.translation[1], r.translation[2]};
  const double box[4] = {r.box[0], r.box[1], r.box[2], r.box[3]};
  std::string hand = "[";
  for (int j = 0; j < kHandJoints; ++j) {
    const double p[3] = {r.hand[3 * j], r.hand[3 * j + 1], r.hand[3 * j + 2]};
    hand += (j ? ", " : "") + vec(p, 3);
  }
  hand += "]";
  std::string message;
  char hex[3];
  for (uint8_t b : encode_pose_message(r)) {
    std::snprintf(hex, sizeof hex, "%02x", b);
    message += hex;
  }
  std::printf(
      "{\n  \"detected\": %s,\n  \"score\": %s,\n  \"rotation\": %s,\n  \"translation\": %s,\n  \"box\": %s,\n"
      "  \"hand\": %s,\n  \"crop\": [%d, %d, %d],\n  \"detections\": %d,\n"
      "  \"timing_ms\": {\"pre\": %s, \"inference\": %s, \"post\": %s},\n  \"message\": \"%s\"\n}\n",
      r.detected ? "true" : "false", num(r.score).c_str(), vec(rot, 3).c_str(), vec(t, 3).c_str(), vec(box, 4).c_str(),
      hand.c_str(), r.crop.x, r.crop.y, r.crop.size, r.detection_count, num(r.timing.pre_ms).c_str(),
      num(r.timing.inference_ms).c_str(), num(r.timing.post_ms).c_str(), message.c_str());
}

void print_text(const PoseResult& r) {
  std::printf("crop       %d x %d at (%d, %d)\n", r.crop.size, r.crop.size, r.crop.x, r.crop.y);
  if (!r.detected) {
    std::printf("no detection above the threshold (pose message: 24 zero bytes)\n");
  } else {
    std::printf("score      %.6f (%d detections after NMS)\n", r.score, r.detection_count);
    std::printf("rotation   [%.6f, %.6f, %.6f] rad (Rodrigues)\n", r.rotation[0], r.rotation[1], r.rotation[2]);
    std::printf("translation [%.6f, %.6f, %.6f] m\n", r.translation[0], r.translation[1], r.translation[2]);
    std::printf("box        [%.1f, %.1f, %.1f, %.1f] px\n", r.box[0], r.box[1], r.box[2], r.box[3]);
    std::printf("wrist      [%.4f, %.4f, %.4f] m\n", r.hand[0], r.hand[1], r.hand[2]);
  }
  std::printf("timing     pre %.3f ms, inference %.3f ms, post %.3f ms\n", r.timing.pre_ms, r.timing.inference_ms,
              r.timing.post_ms);
}

}  // namespace

int estimate_command(int argc, char** argv) {
  Args args;
  if (const int code = parse_command_line(kEstimateSpec, argc, argv, &args); code >= 0) return code;
  if (args.positional().size() != 1 || !args.has("frame")) return usage_error(kEstimateSpec, "needs one MODEL.egp and --frame");
  const std::string frame_path = args.get("frame"), format_name = args.get("format", "auto");
  const bool image = format_name == "png" || format_name == "jpeg" || format_name == "jpg" ||
                     (format_name == "auto" && is_image_file_name(frame_path));
  PixelFormat format = PixelFormat::kNv12;
  if (!image) {
    if (format_name == "auto")
      return usage_error(kEstimateSpec, "--format auto knows .png/.jpg/.jpeg; a raw frame '" + frame_path +
                                            "' needs --format nv12|i420|bgra|bgr|rgb");
    if (!parse_pixel_format(format_name, &format))
      return usage_error(kEstimateSpec, "--format must be auto, png, jpeg, nv12, i420, bgra, bgr or rgb, got '" +
                                            format_name + "'");
    if (!args.has("width") || !args.has("height")) return usage_error(kEstimateSpec, "a raw frame needs --width and --height");
  }
  int width = 0, height = 0, stride = 0, threads = 0, crop = 0;
  Status st = args.get_int("width", 0, 1, kMaxFrameSide, &width);
  if (st.ok()) st = args.get_int("height", 0, 1, kMaxFrameSide, &height);
  if (st.ok()) st = args.get_int("stride", 0, 0, 4 * kMaxFrameSide, &stride);
  if (st.ok()) st = args.get_int("threads", 0, 0, kMaxSessionThreads, &threads);
  if (st.ok()) st = args.get_int("crop", 0, 0, kMaxFrameSide, &crop);
  Precision precision = Precision::kAuto;
  if (st.ok()) st = precision_option(args, &precision);
  if (!st.ok()) return usage_error(kEstimateSpec, st.message());
  if (args.has("overlay") && !have_pictures())
    return report_failure("estimate", "--overlay: this egopose was built without OpenCV, which draws the overlay");

  std::vector<uint8_t> pixels;
  Frame frame;
  if (image) {
    st = read_image_frame(frame_path, &pixels, &frame);
  } else {
    // The frame file must be exactly the size its format, dimensions and stride describe.
    size_t need = 0;
    st = contiguous_frame_bytes(format, width, height, stride, &need);
    if (st.ok()) {
      const std::string layout = "a " + std::to_string(width) + "x" + std::to_string(height) + " " +
                                 pixel_format_name(format) + " frame" +
                                 (stride ? " with stride " + std::to_string(stride) : std::string()) + " has " +
                                 std::to_string(need);
      // Never more than the frame needs (+1 to see "too long"): /dev/zero or a huge file cannot exhaust memory.
      st = read_regular_file(frame_path, need, "frame file", &pixels);
      if (st.code() == StatusCode::kInvalidArgument) st = invalid_argument(st.message() + "; " + layout);
      if (st.ok() && pixels.size() != need)
        st = invalid_argument("frame file '" + frame_path + "' has " + std::to_string(pixels.size()) + " bytes; " + layout);
    }
    if (st.ok()) st = make_frame(format, width, height, stride, pixels.data(), pixels.size(), &frame);
  }

  EngineOptions options;
  options.threads = threads;
  options.precision = precision;
  options.crop_size = crop;
  options.post.mode = args.has("original") ? DecodeMode::kOriginal : DecodeMode::kConsistent;
  if (const Status threshold = score_threshold_option(args, &options); !threshold.ok())
    return usage_error(kEstimateSpec, threshold.message());
  CameraParams camera_file;
  const bool have_camera = args.has("camera");
  if (st.ok() && have_camera) st = read_camera_file(args.get("camera"), &camera_file);
  std::unique_ptr<PoseEngine> engine;
  if (st.ok()) st = PoseEngine::create_from_file(args.positional()[0], options, &engine);
  if (st.ok() && have_camera) {
    if (options.post.mode == DecodeMode::kOriginal) {
      st = engine->set_original_camera(camera_file);
    } else {
      CameraIntrinsics camera;
      st = camera_from_params(camera_file, &camera);
      if (st.ok()) st = engine->set_camera(camera);
      if (!st.ok()) st = invalid_argument(args.get("camera") + ": " + st.message());
    }
  }
  PoseResult result;
  if (st.ok()) st = engine->estimate(frame, &result);
  if (st.ok() && args.has("overlay"))
    st = write_overlay(args.get("overlay"), frame, result, engine->camera_for(frame.width, frame.height));
  if (!st.ok()) return report_failure("estimate", st.to_string().c_str());
  if (args.has("json")) {
    print_json(result);
  } else {
    print_text(result);
  }
  if (args.has("overlay")) std::fprintf(args.has("json") ? stderr : stdout, "overlay    wrote %s\n", args.get("overlay").c_str());
  return 0;
}

}  // namespace egp::cli

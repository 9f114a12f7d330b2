// The engines against bad input and contention: absurd camera intrinsics are refused by name and
// never turn into an infinite pose reported as detected; configuration calls wait only for the
// frame in progress while the async worker is saturated.
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <thread>
#include <vector>

#include "platform/engine/async_pose_engine.h"
#include "tests/platform/frame_gen.h"
#include "tests/platform/pose_test_graph.h"
#include "tests/support/test_random.h"

namespace egp {
namespace {

using Clock = std::chrono::steady_clock;

double ms_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

std::unique_ptr<PoseEngine> make_engine(int threads = 1) {
  test::PoseGraphOptions g;
  g.score_bias = 0.5f;  // most anchors pass the threshold: every frame is "detected"
  const std::vector<uint8_t> file = test::pose_test_graph(g);
  EngineOptions o;
  o.threads = threads;
  std::unique_ptr<PoseEngine> engine;
  const Status st = PoseEngine::create_from_buffer(file.data(), file.size(), o, &engine);
  REQUIRE_MESSAGE(st.ok(), st.to_string());
  return engine;
}

test::OwnedFrame make_frame(uint64_t seed) {
  auto rng = test::make_rng(seed);
  const int pad[3] = {0, 0, 0};
  return test::random_frame(rng, PixelFormat::kNv12, 896, 504, pad);
}

TEST_CASE("camera: absurd intrinsics are refused, naming the value") {
  auto engine = make_engine();
  const double huge[] = {1e308, -1e308, 1e300, std::numeric_limits<double>::infinity(), 1e7};
  for (double v : huge) {
    for (int field = 0; field < 5; ++field) {
      CameraIntrinsics c = hololens2_pv_camera();
      double* values[5] = {&c.fx, &c.fy, &c.cx, &c.cy, &c.tz_scale};
      static const char* const kNames[5] = {"fx", "fy", "cx", "cy", "tz_scale"};
      *values[field] = v;
      CAPTURE(kNames[field]);
      CAPTURE(v);
      const Status st = engine->set_camera(c);
      CHECK(st.code() == StatusCode::kInvalidArgument);
      CHECK(st.message().find(kNames[field]) != std::string::npos);
    }
  }
  CameraIntrinsics tiny = hololens2_pv_camera();
  tiny.fx = 1e-300;
  CHECK(engine->set_camera(tiny).message().find("fx") != std::string::npos);
  CameraParams original;
  original.image_scale = 1e30;
  CHECK(engine->set_original_camera(original).message().find("image_scale") != std::string::npos);
  original = CameraParams();
  original.px = -1e300;
  CHECK(engine->set_original_camera(original).message().find("px") != std::string::npos);
}

TEST_CASE("camera: at the edges of the sane range the pose stays finite, in the result and the message") {
  auto engine = make_engine();
  test::OwnedFrame f = make_frame(71);
  const double focals[] = {kMinFocalPx, kMaxFocalPx};
  const double centres[] = {-kMaxPrincipalPointPx, kMaxPrincipalPointPx};
  const double scales[] = {kMinTzScale, kMaxTzScale};
  int detected = 0;
  for (double fx : focals)
    for (double c : centres)
      for (double tz : scales) {
        CameraIntrinsics cam{fx, fx, c, c, tz};
        REQUIRE(engine->set_camera(cam).ok());
        PoseResult r;
        REQUIRE(engine->estimate(f.frame, &r).ok());
        CAPTURE(fx);
        CAPTURE(c);
        CAPTURE(tz);
        CHECK(r.crop.size >= 1);
        float message[6];
        const auto bytes = encode_pose_message(r);
        decode_pose_message(bytes.data(), message);
        for (float v : message) CHECK(std::isfinite(v));
        if (!r.detected) continue;
        ++detected;
        CHECK(r.rotation.allFinite());
        CHECK(r.translation.allFinite());
        for (int i = 0; i < 3; ++i) CHECK(std::fabs(r.translation[i]) <= std::numeric_limits<float>::max());
      }
  CHECK(detected > 0);  // the bias makes detections: the checks above did run on real poses
}

TEST_CASE("engine: a pose that is not finite in float32 is never reported as detected") {
  test::PoseGraphOptions g;
  g.score_bias = 0.5f;
  g.depth_bias = 1e36f;  // finite raw outputs and a camera in range, but Tz = 1e39 m overflows float32
  const std::vector<uint8_t> file = test::pose_test_graph(g);
  std::unique_ptr<PoseEngine> engine;
  REQUIRE(PoseEngine::create_from_buffer(file.data(), file.size(), EngineOptions(), &engine).ok());
  CameraIntrinsics camera = hololens2_pv_camera();
  camera.tz_scale = kMaxTzScale;
  REQUIRE(engine->set_camera(camera).ok());
  test::OwnedFrame f = make_frame(91);
  PoseResult r;
  REQUIRE(engine->estimate(f.frame, &r).ok());
  CHECK_FALSE(r.detected);
  CHECK(engine->detections().empty());
  for (uint8_t b : encode_pose_message(r)) CHECK(b == 0);
  // The same graph without the overflow detects: the scores did pass the threshold.
  g.depth_bias = 0.0f;
  const std::vector<uint8_t> ok_file = test::pose_test_graph(g);
  REQUIRE(PoseEngine::create_from_buffer(ok_file.data(), ok_file.size(), EngineOptions(), &engine).ok());
  REQUIRE(engine->set_camera(camera).ok());
  REQUIRE(engine->estimate(f.frame, &r).ok());
  CHECK(r.detected);
}

TEST_CASE("pose message: a non-finite pose is sent as 24 zero bytes, never as inf or NaN") {
  PoseResult r;
  r.detected = true;
  r.rotation = Eigen::Vector3d(0.1, 0.2, 0.3);
  r.translation = Eigen::Vector3d(0.0, 0.0, 1e300);  // finite as a double, inf as a float
  for (uint8_t b : encode_pose_message(r)) CHECK(b == 0);
  r.translation = Eigen::Vector3d(std::nan(""), 0.0, 0.5);
  for (uint8_t b : encode_pose_message(r)) CHECK(b == 0);
  r.translation = Eigen::Vector3d(0.0, 0.0, 0.5);
  float v[6];
  const auto bytes = encode_pose_message(r);
  decode_pose_message(bytes.data(), v);
  CHECK(v[5] == 0.5f);
  CHECK(v[0] == doctest::Approx(0.1));
}

// Two producers saturate the engine (the worker on submitted frames, a thread calling estimate()
// back to back) while a third thread makes configuration calls. Each call must wait only for
// the frame in progress and the one call queued before it: at most two frame times. The session
// runs on every available core, as by default: then the busy threads outnumber the cores and
// an unfair lock lets the worker take it back frame after frame.
TEST_CASE("async: configuration calls wait at most two frame times while two producers saturate the engine") {
  AsyncPoseEngine engine(make_engine(0));
  test::OwnedFrame frames[2] = {make_frame(81), make_frame(82)};
  std::atomic<bool> stop{false};
  std::atomic<double> longest_frame_ms{0};
  auto note_frame = [&](const PoseResult& r) {
    const double ms = r.timing.pre_ms + r.timing.inference_ms + r.timing.post_ms;
    double seen = longest_frame_ms.load();
    while (ms > seen && !longest_frame_ms.compare_exchange_weak(seen, ms)) {
    }
  };
  std::thread submitter([&] {
    for (int i = 0; !stop; ++i) {
      CHECK(engine.submit(frames[i % 2].frame).ok());
      PoseResult r;
      if (engine.latest_result(&r)) note_frame(r);
      std::this_thread::yield();
    }
  });
  std::thread estimator([&] {
    while (!stop) {
      PoseResult r;
      CHECK(engine.estimate(frames[1].frame, &r).ok());
      note_frame(r);
    }
  });
  PoseResult first;
  CHECK(engine.wait_for_result(1, 10000, &first));  // no REQUIRE: the threads must be joined

  const EngineOptions options = engine.options();
  const CameraIntrinsics camera = hololens2_pv_camera();
  const std::function<void()> calls[] = {
      [&] { CHECK(engine.set_options(options).ok()); },
      [&] { CHECK(engine.set_camera(camera).ok()); },
      [&] { engine.reset(); },
      [&] { (void)engine.stats(); },
      [&] { (void)engine.options(); },
      [&] {
        PoseResult r;
        CHECK(engine.estimate(frames[0].frame, &r).ok());
        note_frame(r);
      },
  };
  constexpr size_t kCalls = sizeof calls / sizeof calls[0];
  const char* const kCallNames[kCalls] = {"set_options", "set_camera", "reset", "stats", "options", "estimate"};
  std::vector<double> worst(kCalls, 0.0);
  for (int round = 0; round < 30; ++round) {
    for (size_t c = 0; c < kCalls; ++c) {
      const Clock::time_point t0 = Clock::now();
      calls[c]();
      worst[c] = std::max(worst[c], ms_between(t0, Clock::now()));
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  stop = true;
  submitter.join();
  estimator.join();
  const AsyncStats s = engine.stats();
  const double frame_ms = longest_frame_ms.load();
  CHECK(s.processed > 10);  // the worker really was busy throughout
  for (size_t c = 0; c < kCalls; ++c) {
    // A sync estimate also runs its own frame. 10% + 10 ms of slack cover wake-up latency on a
    // loaded machine; unfair locking cost whole seconds (up to 10.8 s here with std::mutex).
    const double bound = (c + 1 == kCalls ? 3 : 2) * frame_ms * 1.1 + 10.0;
    MESSAGE(std::string(kCallNames[c]) << ": worst " << worst[c] << " ms, bound " << bound << " ms (longest frame " << frame_ms
                          << " ms, " << s.processed << " worker frames)");
    CHECK(worst[c] <= bound);
  }
}

}  // namespace
}  // namespace egp

// AsyncPoseEngine: latest frame wins, results tagged with the frame's id and timestamp, a
// non-blocking submit, concurrent readers and a concurrent synchronous caller. Its own binary so
// that it can be built and run under ThreadSanitizer (-DEGP_SANITIZE=thread); the session runs
// with threads = 1 because XNNPACK and pthreadpool are not TSan-instrumented.
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <thread>
#include <vector>

#include "platform/engine/async_pose_engine.h"
#include "tests/platform/frame_gen.h"
#include "tests/platform/pose_test_graph.h"
#include "tests/support/test_random.h"

namespace egp {
namespace {

using Clock = std::chrono::steady_clock;

std::unique_ptr<AsyncPoseEngine> make_async(const std::string& model_path = "") {
  std::unique_ptr<PoseEngine> engine;
  EngineOptions o;
  o.threads = 1;
  Status st;
  if (model_path.empty()) {
    test::PoseGraphOptions g;
    g.score_bias = 0.5f;
    const std::vector<uint8_t> file = test::pose_test_graph(g);
    st = PoseEngine::create_from_buffer(file.data(), file.size(), o, &engine);
  } else {
    st = PoseEngine::create_from_file(model_path, o, &engine);
  }
  REQUIRE_MESSAGE(st.ok(), st.to_string());
  return std::make_unique<AsyncPoseEngine>(std::move(engine));
}

const int kPad[3] = {32, 32, 0};

std::vector<test::OwnedFrame> make_frames(int count, uint64_t salt) {
  auto rng = test::make_rng(salt);
  std::vector<test::OwnedFrame> frames;
  for (int i = 0; i < count; ++i) {
    frames.push_back(test::random_frame(rng, PixelFormat::kNv12, 896, 504, kPad));
    frames.back().frame.timestamp_ns = 1000000 + 33333333LL * i;
  }
  return frames;
}

TEST_CASE("async: the newest frame wins, every frame is processed or counted as dropped") {
  auto engine = make_async();
  auto frames = make_frames(4, 501);
  PoseResult r;
  CHECK_FALSE(engine->latest_result(&r));
  const int n = 60;
  uint64_t last_id = 0;
  for (int i = 0; i < n; ++i) {
    test::OwnedFrame& f = frames[static_cast<size_t>(i % 4)];
    f.frame.timestamp_ns = 1000 + 10LL * i;
    REQUIRE(engine->submit(f.frame, &last_id).ok());
    CHECK(last_id == static_cast<uint64_t>(i + 1));
  }
  REQUIRE(engine->wait_idle(60000));
  const AsyncStats s = engine->stats();
  CHECK(s.submitted == static_cast<uint64_t>(n));
  CHECK(s.processed + s.dropped == s.submitted);
  CHECK(s.failed == 0);
  CHECK(s.processed >= 1);
  MESSAGE("submitted " << s.submitted << ", processed " << s.processed << ", dropped " << s.dropped);
  REQUIRE(engine->latest_result(&r));
  CHECK(r.frame_id == last_id);                 // the newest frame was processed
  CHECK(r.timestamp_ns == 1000 + 10LL * (n - 1));  // tagged with its timestamp
  CHECK(engine->last_error().ok());
}

TEST_CASE("async: results are tagged with their frame's id and timestamp, ids only increase") {
  auto engine = make_async();
  auto frames = make_frames(3, 502);
  uint64_t previous = 0;
  for (int i = 0; i < 12; ++i) {
    test::OwnedFrame& f = frames[static_cast<size_t>(i % 3)];
    f.frame.timestamp_ns = 5000 + 7LL * i;
    uint64_t id = 0;
    REQUIRE(engine->submit(f.frame, &id).ok());
    PoseResult r;
    REQUIRE(engine->wait_for_result(id, 60000, &r));
    CHECK(r.frame_id == id);
    CHECK(r.timestamp_ns == 5000 + 7LL * i);
    CHECK(r.frame_id > previous);
    previous = r.frame_id;
  }
  PoseResult r;
  CHECK_FALSE(engine->wait_for_result(previous + 1, 10, &r));  // nothing newer: times out
}

TEST_CASE("async: readers, a synchronous caller and option changes run concurrently with the producer") {
  auto engine = make_async();
  auto frames = make_frames(3, 503);
  auto sync_frames = make_frames(1, 504);
  std::atomic<bool> done{false};
  std::atomic<int> reads{0}, sync_runs{0};
  std::thread reader([&] {
    PoseResult r;
    uint64_t last = 0;
    while (!done.load()) {
      if (engine->latest_result(&r)) {
        CHECK(r.frame_id >= last);
        last = r.frame_id;
      }
      (void)engine->stats();
      reads.fetch_add(1);
      std::this_thread::yield();
    }
  });
  std::thread sync_caller([&] {
    PoseResult r;
    for (int i = 0; i < 5; ++i) {
      CHECK(engine->estimate(sync_frames[0].frame, &r).ok());
      sync_runs.fetch_add(1);
    }
  });
  std::thread configurer([&] {
    for (int i = 0; i < 5; ++i) {
      EngineOptions o = engine->options();
      o.filter.enabled = (i % 2) == 0;
      o.tracking.smoothing = 0.3f + 0.1f * static_cast<float>(i);
      CHECK(engine->set_options(o).ok());
      engine->reset();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  for (int i = 0; i < 40; ++i) {
    REQUIRE(engine->submit(frames[static_cast<size_t>(i % 3)].frame).ok());
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  sync_caller.join();
  configurer.join();
  REQUIRE(engine->wait_idle(60000));
  done = true;
  reader.join();
  CHECK(sync_runs.load() == 5);
  CHECK(reads.load() > 0);
  const AsyncStats s = engine->stats();
  CHECK(s.processed + s.dropped == 40);
}

TEST_CASE("async: two producers at once: one is refused (busy), nothing breaks") {
  auto engine = make_async();
  auto a = make_frames(2, 505);
  std::atomic<int> ok{0}, busy{0};
  const auto produce = [&](int which) {
    for (int i = 0; i < 30; ++i) {
      bool is_busy = false;
      const Status st = engine->submit(a[static_cast<size_t>(which)].frame, nullptr, &is_busy);
      if (st.ok()) {
        ok.fetch_add(1);
      } else {
        CHECK(is_busy);
        busy.fetch_add(1);
      }
    }
  };
  std::thread t1(produce, 0), t2(produce, 1);
  t1.join();
  t2.join();
  REQUIRE(engine->wait_idle(60000));
  CHECK(ok.load() + busy.load() == 60);
  CHECK(engine->stats().submitted == static_cast<uint64_t>(ok.load()));
}

TEST_CASE("async: an invalid frame is refused at submit, destroying a busy engine joins cleanly") {
  auto engine = make_async();
  auto frames = make_frames(1, 506);
  Frame bad = frames[0].frame;
  bad.width = 895;
  CHECK_FALSE(engine->submit(bad).ok());
  CHECK(engine->stats().submitted == 0);
  for (int i = 0; i < 5; ++i) REQUIRE(engine->submit(frames[0].frame).ok());
  CHECK(engine->stats().submitted == 5);
  // The destructor finishes the frame in progress and joins: it must return, not deadlock.
  auto destroyed = std::async(std::launch::async, [&engine] { engine.reset(); });
  CHECK_MESSAGE(destroyed.wait_for(std::chrono::seconds(60)) == std::future_status::ready,
                "destroying a busy engine did not return within 60 s");
  destroyed.wait();
}

TEST_CASE("async: submit does not wait for inference (real network)") {
  const std::string path = EGP_REAL_MODEL;
  REQUIRE_MESSAGE(std::filesystem::exists(path), path << " is missing: the ctest fixture real_model converts it");
  auto engine = make_async(path);
  auto frames = make_frames(2, 507);
  std::vector<double> submit_ms;
  uint64_t id = 0;
  for (int i = 0; i < 21; ++i) {
    const auto t0 = Clock::now();
    REQUIRE(engine->submit(frames[static_cast<size_t>(i % 2)].frame, &id).ok());
    // The first submit also starts the worker thread: it is not counted.
    if (i > 0) submit_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  PoseResult r;
  REQUIRE(engine->wait_for_result(id, 120000, &r));
  const AsyncStats s = engine->stats();
  std::sort(submit_ms.begin(), submit_ms.end());
  const double median_submit = submit_ms[submit_ms.size() / 2];
  MESSAGE("submit median " << median_submit << " ms, worst " << submit_ms.back() << " ms; inference "
                           << r.timing.inference_ms << " ms; processed " << s.processed << ", dropped " << s.dropped);
  CHECK(s.dropped > 0);  // 21 frames in ~21+ ms against the full network's inference
  CHECK(median_submit < r.timing.inference_ms / 4);
}

}  // namespace
}  // namespace egp

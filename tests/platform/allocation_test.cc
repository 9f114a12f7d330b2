// No allocation per frame after warm-up: pre-processing, the synchronous engine, and the async
// submit path (its own binary: it links the counting operator new).
#include <doctest/doctest.h>

#include "platform/engine/async_pose_engine.h"
#include "tests/platform/frame_gen.h"
#include "tests/platform/pose_test_graph.h"
#include "tests/support/counting_allocator.h"
#include "tests/support/test_random.h"

namespace egp {
namespace {

const int kPad[3] = {16, 16, 0};

std::unique_ptr<PoseEngine> make_engine() {
  test::PoseGraphOptions g;
  g.score_bias = 0.5f;  // detections every frame: decode, tracking and the filter all run
  const std::vector<uint8_t> file = test::pose_test_graph(g);
  EngineOptions o;
  o.filter.enabled = true;
  std::unique_ptr<PoseEngine> e;
  const Status st = PoseEngine::create_from_buffer(file.data(), file.size(), o, &e);
  REQUIRE_MESSAGE(st.ok(), st.to_string());
  return e;
}

TEST_CASE("allocation: Preprocessor::run allocates nothing once it has seen the largest crop") {
  auto rng = test::make_rng(601);
  test::OwnedFrame f = test::random_frame(rng, PixelFormat::kNv12, 896, 504, kPad);
  std::vector<float> out(3 * 256 * 256);
  Preprocessor pre;
  REQUIRE(pre.run(f.frame, centre_crop(896, 504, 504), 256, out.data()).ok());  // warm-up, largest
  const uint64_t before = test::allocation_count();
  for (int size : {367, 256, 504, 300}) {
    const Status st = pre.run(f.frame, centre_crop(896, 504, size), 256, out.data());
    CHECK(st.ok());
  }
  CHECK(test::allocation_count() - before == 0);
}

TEST_CASE("allocation: PoseEngine::estimate allocates nothing after the first frame") {
  auto engine = make_engine();
  auto rng = test::make_rng(602);
  test::OwnedFrame f = test::random_frame(rng, PixelFormat::kNv12, 896, 504, kPad);
  PoseResult r;
  f.frame.timestamp_ns = 1;
  REQUIRE(engine->estimate(f.frame, &r).ok());
  REQUIRE(r.detected);
  uint64_t allocations = 0;
  bool all_ok = true;
  for (int i = 0; i < 20; ++i) {
    f.frame.timestamp_ns = 1 + 33333333LL * (i + 1);
    const uint64_t before = test::allocation_count();
    all_ok = engine->estimate(f.frame, &r).ok() && all_ok;
    allocations += test::allocation_count() - before;
  }
  CHECK(all_ok);
  CHECK(allocations == 0);
}

TEST_CASE("allocation: AsyncPoseEngine::submit allocates nothing once its three slots are warm") {
  auto engine = std::make_unique<AsyncPoseEngine>(make_engine());
  auto rng = test::make_rng(603);
  test::OwnedFrame f = test::random_frame(rng, PixelFormat::kNv12, 896, 504, kPad);
  // Warm-up: every slot sees a frame of this size (and the worker thread is started).
  for (int i = 0; i < 6; ++i) {
    REQUIRE(engine->submit(f.frame).ok());
    REQUIRE(engine->wait_idle(60000));
  }
  const uint64_t thread_before = test::thread_allocation_count();
  const uint64_t global_before = test::allocation_count();
  bool all_ok = true;
  for (int i = 0; i < 50; ++i) all_ok = engine->submit(f.frame).ok() && all_ok;
  const uint64_t submit_allocations = test::thread_allocation_count() - thread_before;
  const bool idle = engine->wait_idle(60000);
  const uint64_t all_allocations = test::allocation_count() - global_before;  // the worker's frames too
  CHECK(all_ok);
  CHECK(idle);
  CHECK(submit_allocations == 0);
  CHECK(all_allocations == 0);
}

}  // namespace
}  // namespace egp

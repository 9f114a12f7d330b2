// PoseEngine: frame -> pre -> session -> post on the in-memory test network (and on the real
// exported model when build/models has it), model checks, bad input.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "apps/egopose/npy_file.h"
#include "apps/egopose/tensor_layout.h"
#include "platform/engine/pose_engine.h"
#include "tests/platform/frame_gen.h"
#include "tests/platform/pose_test_graph.h"
#include "tests/support/test_random.h"

namespace egp {
namespace {

std::unique_ptr<PoseEngine> make_engine(const test::PoseGraphOptions& g = test::PoseGraphOptions(),
                                        const EngineOptions& o = EngineOptions()) {
  const std::vector<uint8_t> file = test::pose_test_graph(g);
  std::unique_ptr<PoseEngine> e;
  const Status st = PoseEngine::create_from_buffer(file.data(), file.size(), o, &e);
  REQUIRE_MESSAGE(st.ok(), st.to_string());
  return e;
}

const int kNoPad[3] = {0, 0, 0};

TEST_CASE("engine: one frame through pre, session and post equals the stages run by hand") {
  test::PoseGraphOptions g;
  g.score_bias = 0.5f;
  EngineOptions o;
  o.tracking.enabled = false;
  auto engine = make_engine(g, o);
  CHECK(engine->input_size() == 128);
  CHECK(engine->anchor_count() == anchor_count(128));
  auto rng = test::make_rng(401);
  const int pad[3] = {16, 16, 0};
  test::OwnedFrame f = test::random_frame(rng, PixelFormat::kNv12, 896, 504, pad);
  f.frame.timestamp_ns = 123456789;
  PoseResult r;
  REQUIRE(engine->estimate(f.frame, &r).ok());
  CHECK(r.timestamp_ns == 123456789);
  CHECK(r.frame_id == 1);
  CHECK(r.timing.pre_ms > 0);
  CHECK(r.timing.inference_ms > 0);
  CHECK(r.timing.post_ms > 0);
  const CropRect base = engine->base_crop(896, 504);
  CHECK(base.size == focal_matched_crop(hololens2_pv_camera(), 128));
  CHECK(r.crop.x == base.x);
  CHECK(r.crop.size == base.size);
  REQUIRE(r.detected);  // the bias makes many anchors pass

  // By hand: the same stages with their own objects.
  std::unique_ptr<Model> model;
  const std::vector<uint8_t> file = test::pose_test_graph(g);
  REQUIRE(Model::load_buffer(file.data(), file.size(), &model).ok());
  std::unique_ptr<Session> session;
  SessionOptions so;
  REQUIRE(Session::create(*model, so, &session).ok());
  Preprocessor pre;
  REQUIRE(pre.run(f.frame, base, 128, session->input().data).ok());
  REQUIRE(session->run().ok());
  RawOutputs raw;
  raw.regression = session->output(static_cast<size_t>(session->find_output("regression"))).data;
  raw.classification = session->output(static_cast<size_t>(session->find_output("classification"))).data;
  raw.rotation = session->output(static_cast<size_t>(session->find_output("rotation"))).data;
  raw.translation = session->output(static_cast<size_t>(session->find_output("translation_raw"))).data;
  raw.hand = session->output(static_cast<size_t>(session->find_output("hand"))).data;
  raw.count = anchor_count(128);
  std::unique_ptr<PoseDecoder> decoder;
  REQUIRE(PoseDecoder::create(128, PostOptions(), &decoder).ok());
  std::vector<Detection> dets;
  REQUIRE(decoder->decode(raw, make_decode_params(DecodeMode::kConsistent, hololens2_pv_camera(), CameraParams(), base.x,
                                                  base.y, base.size, 128),
                          &dets)
              .ok());
  REQUIRE(!dets.empty());
  CHECK(dets.size() == engine->detections().size());
  CHECK(r.anchor == dets[0].anchor);
  CHECK(r.score == dets[0].score);
  CHECK((r.translation - dets[0].translation).norm() == 0);
  CHECK((r.rotation - dets[0].rotation).norm() == 0);
  for (int i = 0; i < 4; ++i) CHECK(r.box[i] == dets[0].box[i]);
  for (int i = 0; i < kHandValues; ++i) CHECK(r.hand[i] == dets[0].hand[i]);
  CHECK(r.detection_count == static_cast<int>(dets.size()));
}

TEST_CASE("engine: every pixel format runs, tracking moves the crop, the original decoding is selectable") {
  test::PoseGraphOptions g;
  g.score_bias = 0.5f;
  auto engine = make_engine(g);
  auto rng = test::make_rng(402);
  for (PixelFormat fmt : {PixelFormat::kNv12, PixelFormat::kI420, PixelFormat::kBgra8, PixelFormat::kBgr8, PixelFormat::kRgb8}) {
    test::OwnedFrame f = test::random_frame(rng, fmt, 640, 360, kNoPad);
    PoseResult r;
    const Status st = engine->estimate(f.frame, &r);
    CHECK_MESSAGE(st.ok(), pixel_format_name(fmt) << ": " << st.to_string());
    CHECK(r.crop.x >= 0);
    CHECK(r.crop.x + r.crop.size <= 640);
  }
  {
    // Tracking: after a detection off the crop's centre, the next frame's crop moves towards it.
    engine->reset();
    test::OwnedFrame f = test::random_frame(rng, PixelFormat::kNv12, 640, 360, kNoPad);
    PoseResult first, second;
    REQUIRE(engine->estimate(f.frame, &first).ok());
    REQUIRE(first.detected);
    const CropRect centre = engine->base_crop(640, 360);
    CHECK(first.crop.x == centre.x);
    CHECK(first.crop.y == centre.y);
    const double bx = 0.5 * (first.box[0] + first.box[2]), by = 0.5 * (first.box[1] + first.box[3]);
    auto distance = [&](const CropRect& c) { return std::hypot(c.x + 0.5 * c.size - bx, c.y + 0.5 * c.size - by); };
    REQUIRE(engine->estimate(f.frame, &second).ok());
    INFO("box centre (" << bx << ", " << by << "), crops at x " << first.crop.x << " then " << second.crop.x);
    REQUIRE(distance(first.crop) > 2.0);  // the detection is off-centre, so there is somewhere to move
    CHECK(distance(second.crop) < distance(first.crop) - 1.0);
  }
  EngineOptions o = engine->options();
  o.post.mode = DecodeMode::kOriginal;
  o.tracking.enabled = false;
  REQUIRE(engine->set_options(o).ok());
  test::OwnedFrame f = test::random_frame(rng, PixelFormat::kNv12, 896, 504, kNoPad);
  PoseResult r;
  REQUIRE(engine->estimate(f.frame, &r).ok());
  CHECK(r.crop.size == 128);  // the original's native-resolution centre crop, at S
  CHECK(r.crop.x == (896 - 128) / 2);
  o.threads = 2;
  CHECK_FALSE(engine->set_options(o).ok());
  o.threads = 1;
  o.crop_size = -3;
  CHECK_FALSE(engine->set_options(o).ok());
}

TEST_CASE("engine: the original decoding reports the box / image_scale, tracking follows the frame box") {
  test::PoseGraphOptions g;
  g.score_bias = 0.5f;
  EngineOptions o;
  o.post.mode = DecodeMode::kOriginal;
  auto engine = make_engine(g, o);
  REQUIRE(engine->set_original_camera(CameraParams{480, 480, 64, 64, 1000, 0.5}).ok());
  auto rng = test::make_rng(404);
  test::OwnedFrame f = test::random_frame(rng, PixelFormat::kNv12, 640, 360, kNoPad);
  PoseResult first, second;
  REQUIRE(engine->estimate(f.frame, &first).ok());
  REQUIRE(first.detected);
  const Detection d = engine->detections().front();
  const CropRect crop = first.crop;
  CHECK(crop.size == 128);
  for (int c = 0; c < 4; ++c) {
    const double offset = c % 2 == 0 ? crop.x : crop.y;
    CHECK(first.box[c] == doctest::Approx(d.box_input[c] / 0.5 + offset));
    CHECK(d.box_frame[c] == doctest::Approx(d.box_input[c] + offset));
    CHECK(first.box_frame[c] == d.box_frame[c]);
  }
  // The next crop is where a tracker told the frame-pixel box puts it, not the reported box.
  const int base = engine->base_crop(640, 360).size;
  CropTracker by_frame_box(o.tracking), by_reported_box(o.tracking);
  by_frame_box.update(true, first.score, d.box_frame, 640, 360, base);
  by_reported_box.update(true, first.score, first.box, 640, 360, base);
  const CropRect want = by_frame_box.next_crop(640, 360, base), wrong = by_reported_box.next_crop(640, 360, base);
  REQUIRE((want.x != wrong.x || want.y != wrong.y));  // the two boxes lead to different crops here
  REQUIRE(engine->estimate(f.frame, &second).ok());
  CHECK(second.crop.x == want.x);
  CHECK(second.crop.y == want.y);
  CHECK(second.crop.size == want.size);
}

TEST_CASE("engine: bad frames are errors, not crashes") {
  auto engine = make_engine();
  std::vector<uint8_t> buf(896 * 504 * 3 / 2, 128);
  Frame f;
  REQUIRE(make_frame(PixelFormat::kNv12, 896, 504, 0, buf.data(), buf.size(), &f).ok());
  PoseResult r;
  CHECK(engine->estimate(f, &r).ok());
  CHECK_FALSE(engine->estimate(f, nullptr).ok());
  Frame odd = f;
  odd.height = 503;
  Status st = engine->estimate(odd, &r);
  CHECK_FALSE(st.ok());
  CHECK_MESSAGE(st.message().find("even") != std::string::npos, st.message());
  Frame null_y = f;
  null_y.planes[0] = nullptr;
  CHECK_FALSE(engine->estimate(null_y, &r).ok());
  Frame tiny_stride = f;
  tiny_stride.strides[1] = 10;
  CHECK_FALSE(engine->estimate(tiny_stride, &r).ok());
  // A frame smaller than the crop still works: the crop shrinks to the frame.
  EngineOptions big_crop = engine->options();
  big_crop.crop_size = 256;
  REQUIRE(engine->set_options(big_crop).ok());
  std::vector<uint8_t> small(3 * 50 * 40);
  Frame sf;
  REQUIRE(make_frame(PixelFormat::kRgb8, 50, 40, 0, small.data(), small.size(), &sf).ok());
  REQUIRE(engine->estimate(sf, &r).ok());
  CHECK(r.crop.size == 40);
  // Camera checks.
  CameraIntrinsics cam = hololens2_pv_camera();
  cam.fy = -1;
  CHECK_FALSE(engine->set_camera(cam).ok());
  CameraParams p;
  p.tz_scale = std::numeric_limits<double>::infinity();
  CHECK_FALSE(engine->set_original_camera(p).ok());
}

TEST_CASE("engine: models that post-processing cannot use are rejected with the reason") {
  const auto error_of = [](const test::PoseGraphOptions& g) {
    const std::vector<uint8_t> file = test::pose_test_graph(g);
    std::unique_ptr<PoseEngine> e;
    const Status st = PoseEngine::create_from_buffer(file.data(), file.size(), EngineOptions(), &e);
    CHECK_FALSE(st.ok());
    CHECK(e == nullptr);
    return st.message();
  };
  test::PoseGraphOptions g;
  g.drop_output = "hand";
  CHECK(error_of(g).find("no output 'hand'") != std::string::npos);
  g = test::PoseGraphOptions();
  g.drop_output = "translation_raw";
  CHECK(error_of(g).find("no output 'translation_raw'") != std::string::npos);
  g = test::PoseGraphOptions();
  g.short_head = true;
  const std::string wrong_n = error_of(g);
  CHECK_MESSAGE(wrong_n.find("output 'regression' has shape (1,3060,4)") != std::string::npos, wrong_n);
  CHECK_MESSAGE(wrong_n.find("(1,3069,4) for the 3069 anchors") != std::string::npos, wrong_n);
  g = test::PoseGraphOptions();
  g.non_square = true;
  const std::string non_square = error_of(g);
  CHECK_MESSAGE(non_square.find("needs NHWC (1,S,S,3)") != std::string::npos, non_square);

  std::unique_ptr<PoseEngine> e;
  Status st = PoseEngine::create_from_file("/nonexistent/model.egp", EngineOptions(), &e);
  CHECK(st.code() == StatusCode::kIoError);
  const std::vector<uint8_t> garbage(4096, 0x5A);
  st = PoseEngine::create_from_buffer(garbage.data(), garbage.size(), EngineOptions(), &e);
  CHECK_FALSE(st.ok());
  st = PoseEngine::create_from_buffer(nullptr, 0, EngineOptions(), &e);
  CHECK_FALSE(st.ok());
  EngineOptions bad;
  bad.threads = 65;
  const std::vector<uint8_t> file = test::pose_test_graph();
  CHECK_FALSE(PoseEngine::create_from_buffer(file.data(), file.size(), bad, &e).ok());
}

// The exported seeded network, converted by the real_model ctest fixture.
std::string real_model_path() {
  const std::string path = EGP_REAL_MODEL;
  REQUIRE_MESSAGE(std::filesystem::exists(path), path << " is missing: the ctest fixture real_model converts it "
                                                         "from the opset-9 export (tools/export_test_models.py)");
  return path;
}

TEST_CASE("engine: the real network, decoding its outputs on the reference input matches the reference") {
  const std::string path = real_model_path();
  const char* dir = std::getenv("EGP_MODELS_DIR");
  const std::string models = dir ? dir : "build/models";
  std::map<std::string, NpyArray> ref;
  REQUIRE(read_npz(models + "/egopose_op9_256.reference.npz", &ref).ok());
  NpyArray input;
  REQUIRE(read_npy(models + "/egopose_op9_256.input.npy", &input).ok());

  std::unique_ptr<Model> model;
  REQUIRE(Model::load_file(path, &model).ok());
  std::unique_ptr<Session> session;
  SessionOptions so;
  so.outputs.assign(kPoseHeadNames, kPoseHeadNames + kPoseHeadCount);
  REQUIRE(Session::create(*model, so, &session).ok());
  nchw_to_nhwc(input.data.data(), 3, 256, 256, session->input().data);
  REQUIRE(session->run().ok());
  RawOutputs ours, theirs;
  const float** o[5] = {&ours.regression, &ours.classification, &ours.rotation, &ours.translation, &ours.hand};
  const float** t[5] = {&theirs.regression, &theirs.classification, &theirs.rotation, &theirs.translation, &theirs.hand};
  for (int h = 0; h < 5; ++h) {
    *o[h] = session->output(static_cast<size_t>(session->find_output(kPoseHeadNames[h]))).data;
    *t[h] = ref[kPoseHeadNames[h]].data.data();
  }
  ours.count = theirs.count = 12276;
  std::unique_ptr<PoseDecoder> decoder;
  REQUIRE(PoseDecoder::create(256, PostOptions(), &decoder).ok());
  const DecodeParams p = make_decode_params(DecodeMode::kOriginal, hololens2_pv_camera(), CameraParams(), 320, 124, 256, 256);
  std::vector<Detection> a, b;
  REQUIRE(decoder->decode(ours, p, &a).ok());
  REQUIRE(decoder->decode(theirs, p, &b).ok());
  REQUIRE(!b.empty());
  REQUIRE(!a.empty());
  CHECK(a[0].anchor == b[0].anchor);
  CHECK(a[0].score == doctest::Approx(b[0].score).epsilon(1e-4));
  CHECK((a[0].translation - b[0].translation).norm() < 1e-3);
  CHECK((a[0].rotation - b[0].rotation).norm() < 1e-3);

  // And the whole engine on a camera frame.
  std::unique_ptr<PoseEngine> engine;
  REQUIRE(PoseEngine::create_from_file(path, EngineOptions(), &engine).ok());
  auto rng = test::make_rng(403);
  test::OwnedFrame f = test::random_frame(rng, PixelFormat::kNv12, 896, 504, kNoPad);
  PoseResult r;
  REQUIRE(engine->estimate(f.frame, &r).ok());
  CHECK(r.crop.size == 367);
  MESSAGE("real model: pre " << r.timing.pre_ms << " ms, inference " << r.timing.inference_ms << " ms, post "
                             << r.timing.post_ms << " ms, " << r.detection_count << " detections");
}

}  // namespace
}  // namespace egp

// Post-processing against an independent NumPy implementation (tests/platform/post_reference.py):
// the C++ side writes raw heads (synthetic, or the seeded network's reference outputs), runs
// the script on them, and compares every detection field. Plus anchors, Rodrigues, NaN input
// and camera-file parsing.
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "apps/egopose/npy_file.h"
#include "platform/post/anchors.h"
#include "platform/post/camera.h"
#include "platform/post/decoder.h"
#include "tests/support/test_random.h"

#ifndef EGP_PYTHON
#define EGP_PYTHON "/usr/bin/python3"
#endif
#ifndef EGP_SOURCE_DIR
#define EGP_SOURCE_DIR "."
#endif

namespace egp {
namespace {

namespace fs = std::filesystem;

const char* const kHeads[5] = {"regression", "classification", "rotation", "translation_raw", "hand"};
const int kWidths[5] = {4, 1, 3, 3, 63};

struct Raw {
  std::vector<float> head[5];
  size_t n = 0;
  RawOutputs view() const {
    RawOutputs r;
    r.regression = head[0].data();
    r.classification = head[1].data();
    r.rotation = head[2].data();
    r.translation = head[3].data();
    r.hand = head[4].data();
    r.count = n;
    return r;
  }
};

struct Setup {
  DecodeMode mode = DecodeMode::kConsistent;
  int input_size = 256;
  CameraIntrinsics camera = hololens2_pv_camera();
  CameraParams original;
  int crop_x = 0, crop_y = 0, crop_size = 256;
  PostOptions post;
};

fs::path make_temp_dir(const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() /
                       ("egp_post_" + tag + "_" + std::to_string(test::test_seed()) + "_" + std::to_string(std::rand()));
  fs::create_directories(dir);
  return dir;
}

std::string g17(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

constexpr size_t kReferenceColumns = 92;  // post_reference.py's expected.npy row

// Runs the NumPy reference on `raw`; returns its rows (D x kReferenceColumns) and anchors.
void run_reference(const Raw& raw, const Setup& s, const std::string& tag, std::vector<std::vector<float>>* rows,
                   NpyArray* anchors, NpyArray* points) {
  const fs::path dir = make_temp_dir(tag);
  for (int h = 0; h < 5; ++h)
    REQUIRE(write_npy((dir / (std::string(kHeads[h]) + ".npy")).string(),
                      {1, static_cast<int64_t>(raw.n), kWidths[h]}, raw.head[h].data())
                .ok());
  {
    std::ofstream p(dir / "params.txt");
    p << "mode " << (s.mode == DecodeMode::kConsistent ? "consistent" : "original") << "\n";
    p << "input_size " << s.input_size << "\n";
    p << "camera " << g17(s.camera.fx) << " " << g17(s.camera.fy) << " " << g17(s.camera.cx) << " " << g17(s.camera.cy)
      << " " << g17(s.camera.tz_scale) << "\n";
    p << "original " << g17(s.original.fx) << " " << g17(s.original.fy) << " " << g17(s.original.px) << " "
      << g17(s.original.py) << " " << g17(s.original.tz_scale) << " " << g17(s.original.image_scale) << "\n";
    p << "crop " << s.crop_x << " " << s.crop_y << " " << s.crop_size << "\n";
    p << "post " << g17(s.post.score_threshold) << " " << g17(s.post.nms_iou) << " " << s.post.max_detections << "\n";
  }
  const std::string cmd = std::string(EGP_PYTHON) + " " + EGP_SOURCE_DIR + "/tests/platform/post_reference.py " +
                          dir.string() + " > " + (dir / "log.txt").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream log(dir / "log.txt");
  std::stringstream log_text;
  log_text << log.rdbuf();
  REQUIRE_MESSAGE(rc == 0, "the NumPy reference failed (" << cmd << "):\n" << log_text.str());
  MESSAGE(tag << ": " << log_text.str());
  NpyArray expected;
  REQUIRE(read_npy((dir / "expected.npy").string(), &expected).ok());
  REQUIRE(read_npy((dir / "anchors.npy").string(), anchors).ok());
  REQUIRE(read_npy((dir / "translation_anchors.npy").string(), points).ok());
  rows->clear();
  const size_t d = expected.shape.empty() ? 0 : static_cast<size_t>(expected.shape[0]);
  REQUIRE(expected.data.size() == d * kReferenceColumns);
  for (size_t i = 0; i < d; ++i)
    rows->emplace_back(expected.data.begin() + i * kReferenceColumns, expected.data.begin() + (i + 1) * kReferenceColumns);
  std::error_code ec;
  fs::remove_all(dir, ec);
}

bool close(double a, double b, double rel, double abs) { return std::fabs(a - b) <= abs + rel * std::fabs(b); }

void compare(const Raw& raw, const Setup& s, const std::string& tag) {
  std::vector<std::vector<float>> rows;
  NpyArray anchors, points;
  run_reference(raw, s, tag, &rows, &anchors, &points);

  std::unique_ptr<PoseDecoder> decoder;
  REQUIRE(PoseDecoder::create(s.input_size, s.post, &decoder).ok());
  const AnchorSet& a = decoder->anchors();
  REQUIRE(anchors.data.size() == a.boxes.size());
  REQUIRE(points.data.size() == a.translation.size());
  size_t anchor_mismatch = 0;
  for (size_t i = 0; i < a.boxes.size(); ++i) anchor_mismatch += std::fabs(anchors.data[i] - a.boxes[i]) > 1e-4f;
  for (size_t i = 0; i < a.translation.size(); ++i) anchor_mismatch += points.data[i] != a.translation[i];
  CHECK_MESSAGE(anchor_mismatch == 0, tag << ": anchors differ from NumPy's in " << anchor_mismatch << " values");

  const DecodeParams params = make_decode_params(s.mode, s.camera, s.original, s.crop_x, s.crop_y, s.crop_size, s.input_size);
  std::vector<Detection> dets;
  REQUIRE(decoder->decode(raw.view(), params, &dets).ok());
  REQUIRE_MESSAGE(dets.size() == rows.size(), tag << ": " << dets.size() << " detections, NumPy has " << rows.size());
  for (size_t k = 0; k < dets.size(); ++k) {
    const Detection& d = dets[k];
    const std::vector<float>& e = rows[k];
    INFO(tag << " detection " << k << " (anchor " << d.anchor << ")");
    REQUIRE(d.anchor == static_cast<int>(e[0]));
    CHECK(d.score == e[1]);
    std::vector<double> got;
    for (int c = 0; c < 4; ++c) got.push_back(d.box_input[c]);
    for (int c = 0; c < 4; ++c) got.push_back(d.box[c]);
    for (int c = 0; c < 4; ++c) got.push_back(d.box_frame[c]);
    for (int c = 0; c < 3; ++c) got.push_back(d.rotation[c]);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) got.push_back(d.rotation_matrix(i, j));
    for (int c = 0; c < 3; ++c) got.push_back(d.translation[c]);
    for (int c = 0; c < kHandValues; ++c) got.push_back(d.hand[c]);
    REQUIRE(got.size() == kReferenceColumns - 2);
    int bad = 0;
    for (size_t c = 0; c < got.size(); ++c) {
      // Expected values are stored as float32: relative 1e-5, absolute 1e-5 (metres, px, rad).
      if (!close(got[c], e[c + 2], 1e-5, 1e-5)) {
        if (++bad <= 5) MESSAGE("field " << c << ": C++ " << got[c] << " NumPy " << e[c + 2]);
      }
    }
    CHECK_MESSAGE(bad == 0, bad << " fields differ");
  }
}

// Synthetic heads: background scores, clusters of high scores (NMS has work), ties, and a few
// non-finite values in candidates and non-candidates.
Raw synthetic_raw(std::mt19937_64& rng, int input_size, int clusters) {
  Raw r;
  r.n = anchor_count(input_size);
  for (int h = 0; h < 5; ++h) r.head[h] = test::random_floats(rng, r.n * static_cast<size_t>(kWidths[h]), -0.5f, 0.5f);
  std::uniform_real_distribution<float> low(0.0f, 0.45f), high(0.5f, 1.0f), z(0.25f, 1.5f);
  for (size_t i = 0; i < r.n; ++i) {
    r.head[1][i] = low(rng);
    r.head[3][3 * i + 2] = z(rng);                               // depth
    for (int j = 0; j < kHandJoints; ++j) r.head[4][63 * i + 3 * j + 2] = z(rng);  // joint depth
  }
  for (int c = 0; c < clusters; ++c) {
    const size_t centre = static_cast<size_t>(test::random_int(rng, 0, static_cast<int>(r.n) - 40));
    for (size_t k = 0; k < 30; ++k) r.head[1][centre + k] = high(rng);
  }
  // Ties: the same score on two anchors.
  r.head[1][5] = r.head[1][7] = 0.875f;
  // Non-finite values: a NaN score, an Inf score, NaN inside a high-scoring candidate's heads.
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  r.head[1][11] = nan;
  r.head[1][12] = inf;
  r.head[1][13] = 0.99f;
  r.head[4][63 * 13 + 40] = nan;
  r.head[1][14] = 0.98f;
  r.head[0][4 * 14 + 3] = inf;
  r.head[1][15] = 0.97f;
  r.head[0][4 * 15 + 3] = 40.0f;  // exp overflows nothing, but the box covers the whole input
  return r;
}

TEST_CASE("post: anchors (counts, offsets, the first 18 by hand)") {
  AnchorSet a;
  REQUIRE(make_anchors(256, &a).ok());
  CHECK(a.count == 12276);
  CHECK(anchor_count(512) == 49104);
  const size_t offsets[5] = {0, 9216, 11520, 12096, 12240};
  for (int l = 0; l < 5; ++l) CHECK(a.level_offset[l] == offsets[l]);
  CHECK(a.translation[0] == 4.0f);
  CHECK(a.translation[1] == 4.0f);
  CHECK(a.translation[2] == 8.0f);
  // The first two P3 cells (centres (4,4) and (12,4)), written by hand from the formula, scale
  // first: half sizes 16·s for ratio 1, (16·s·√2, 16·s/√2) for ratio 0.5, swapped for ratio 2,
  // with s = 1, 1.2599211, 1.5874011.
  const float half[9][2] = {{16.0f, 16.0f},         {22.627417f, 11.313708f}, {11.313708f, 22.627417f},
                            {20.158737f, 20.158737f}, {28.508759f, 14.254380f}, {14.254380f, 28.508759f},
                            {25.398417f, 25.398417f}, {35.918785f, 17.959393f}, {17.959393f, 35.918785f}};
  for (int cell = 0; cell < 2; ++cell) {
    const float cx = cell == 0 ? 4.0f : 12.0f;
    for (int k = 0; k < 9; ++k) {
      const float* b = &a.boxes[(cell * 9 + k) * 4];
      INFO("anchor " << cell * 9 + k);
      CHECK(b[0] == doctest::Approx(cx - half[k][0]).epsilon(1e-6));
      CHECK(b[1] == doctest::Approx(4.0f - half[k][1]).epsilon(1e-6));
      CHECK(b[2] == doctest::Approx(cx + half[k][0]).epsilon(1e-6));
      CHECK(b[3] == doctest::Approx(4.0f + half[k][1]).epsilon(1e-6));
    }
  }
  CHECK(a.boxes[0] == -12.0f);
  CHECK(a.boxes[3] == 20.0f);
  // A P6 cell (the C# log's anchor 12186) shares its centre across its 9 anchors.
  const float* t = &a.translation[12186 * 3];
  CHECK(t[2] == 64.0f);
  CHECK_FALSE(make_anchors(0, &a).ok());
}

TEST_CASE("post: matches NumPy on synthetic heads (consistent decoding, focal-matched off-centre crop)") {
  auto rng = test::make_rng(201);
  Raw raw = synthetic_raw(rng, 256, 8);
  Setup s;
  s.crop_size = focal_matched_crop(s.camera, 256);
  CHECK(s.crop_size == 367);
  s.crop_x = 520;  // the tracked crop near the right edge of the 896x504 frame
  s.crop_y = 100;
  compare(raw, s, "synthetic_consistent");
}

TEST_CASE("post: matches NumPy on synthetic heads (original decoding, many detections, other NMS)") {
  auto rng = test::make_rng(202);
  Raw raw = synthetic_raw(rng, 256, 20);
  Setup s;
  s.mode = DecodeMode::kOriginal;
  s.crop_x = 320;
  s.crop_y = 124;
  s.crop_size = 256;
  s.post.max_detections = 100;
  s.post.nms_iou = 0.3f;
  s.post.score_threshold = 0.6f;
  compare(raw, s, "synthetic_original");
}

TEST_CASE("post: matches NumPy on a 128 input (3069 anchors) with a custom 6-vector") {
  auto rng = test::make_rng(203);
  Raw raw = synthetic_raw(rng, 128, 5);
  Setup s;
  s.input_size = 128;
  s.mode = DecodeMode::kOriginal;
  s.original = CameraParams{572.41, 573.57, 325.26, 242.05, 1000, 0.5};
  s.crop_size = 256;
  compare(raw, s, "synthetic_128");
}

TEST_CASE("post: matches NumPy on the seeded network's reference outputs (both modes)") {
  const char* dir = std::getenv("EGP_MODELS_DIR");
  const std::string path = std::string(dir ? dir : "build/models") + "/egopose_op9_256.reference.npz";
  std::map<std::string, NpyArray> npz;
  const Status st = read_npz(path, &npz);
  REQUIRE_MESSAGE(st.ok(), st.to_string() << " (export it with /usr/bin/python3 tools/export_test_models.py --out-dir "
                                          << (dir ? dir : "build/models") << " --only egopose_op9_256)");
  Raw raw;
  raw.n = 12276;
  for (int h = 0; h < 5; ++h) {
    REQUIRE(npz.count(kHeads[h]));
    raw.head[h] = npz[kHeads[h]].data;
    REQUIRE(raw.head[h].size() == raw.n * static_cast<size_t>(kWidths[h]));
  }
  Setup s;
  s.crop_size = 367;
  s.crop_x = (896 - 367) / 2;
  s.crop_y = (504 - 367) / 2;
  compare(raw, s, "reference_consistent");
  s.mode = DecodeMode::kOriginal;
  s.crop_size = 256;
  s.crop_x = 320;
  s.crop_y = 124;
  compare(raw, s, "reference_original");
  // A 6-vector whose image_scale is not 1: box and translation are both divided by it.
  s.original = CameraParams{480, 480, 256, 256, 1000, 0.5};
  compare(raw, s, "reference_original_half_scale");
}

TEST_CASE("post: the original decoding divides the box by image_scale 0.5, as the original's evaluation") {
  // The original, on a 256 input made from an image at image_scale 0.5: RegressBoxes (no
  // variances), ClipBoxes to [0, S-1], then eval/common.py's `boxes /= scale`. Its pipeline has
  // no crop, so the crop is the whole 256 input at (0, 0).
  Raw raw;
  raw.n = 12276;
  for (int h = 0; h < 5; ++h) raw.head[h].assign(raw.n * static_cast<size_t>(kWidths[h]), 0.0f);
  const size_t i = (2 * 32 + 3) * 9 + 4;  // P3 cell (28, 20), anchor 4: half sizes 28.508759 x 14.254380
  raw.head[1][i] = 0.9f;
  const float ty = 0.5f, tx = 0.5f, th = 0.6931472f, tw = 0.0f;  // h doubled
  raw.head[0][4 * i + 0] = ty;
  raw.head[0][4 * i + 1] = tx;
  raw.head[0][4 * i + 2] = th;
  raw.head[0][4 * i + 3] = tw;
  raw.head[3][3 * i + 2] = 0.5f;
  std::unique_ptr<PoseDecoder> decoder;
  REQUIRE(PoseDecoder::create(256, PostOptions(), &decoder).ok());
  const float* anchor = &decoder->anchors().boxes[4 * i];
  CHECK(anchor[0] == doctest::Approx(28 - 28.508759));
  CHECK(anchor[3] == doctest::Approx(20 + 14.254380));
  const double wa = anchor[2] - anchor[0], ha = anchor[3] - anchor[1];
  const double cx = 0.5 * (anchor[0] + anchor[2]) + tx * wa, cy = 0.5 * (anchor[1] + anchor[3]) + ty * ha;
  const double w = std::exp(tw) * wa, h = std::exp(th) * ha;
  const double image_scale = 0.5;
  const double original[4] = {std::clamp(cx - w / 2, 0.0, 255.0) / image_scale, std::clamp(cy - h / 2, 0.0, 255.0) / image_scale,
                              std::clamp(cx + w / 2, 0.0, 255.0) / image_scale, std::clamp(cy + h / 2, 0.0, 255.0) / image_scale};
  CHECK(original[0] == doctest::Approx(56.0).epsilon(1e-6));  // x1 = 28 (the anchor's left edge moved by half its width)

  CameraParams six{480, 480, 128, 128, 1000, image_scale};
  const DecodeParams p = make_decode_params(DecodeMode::kOriginal, hololens2_pv_camera(), six, 0, 0, 256, 256);
  std::vector<Detection> dets;
  REQUIRE(decoder->decode(raw.view(), p, &dets).ok());
  REQUIRE(dets.size() == 1);
  for (int c = 0; c < 4; ++c) {
    INFO("coordinate " << c);
    CHECK(dets[0].box[c] == doctest::Approx(original[c]).epsilon(1e-6));
    CHECK(dets[0].box_frame[c] == dets[0].box_input[c]);  // the frame is the input: crop scale 1, no offset
  }
  // The box centre and the translation's centre point live in the same pixels: u / image_scale.
  const double u = (dets[0].translation.x() * 1000 / 500) * 480 + 128;
  CHECK(u == doctest::Approx(28 / image_scale));  // the anchor point (28, 20), no offset
  // With a crop offset (the engine's centre crop of a larger frame) the box moves by it.
  const DecodeParams shifted = make_decode_params(DecodeMode::kOriginal, hololens2_pv_camera(), six, 320, 124, 256, 256);
  REQUIRE(decoder->decode(raw.view(), shifted, &dets).ok());
  REQUIRE(dets.size() == 1);
  CHECK(dets[0].box[0] == doctest::Approx(original[0] + 320).epsilon(1e-6));
  CHECK(dets[0].box[3] == doctest::Approx(original[3] + 124).epsilon(1e-6));
  CHECK(dets[0].box_frame[0] == doctest::Approx(dets[0].box_input[0] + 320));
}

TEST_CASE("post: the original decoding of a hand-made anchor (translation formula by hand)") {
  // One candidate at P3 cell (row 2, col 3), anchor 4: (cx, cy, stride) = (28, 20, 8).
  Raw raw;
  raw.n = 12276;
  for (int h = 0; h < 5; ++h) raw.head[h].assign(raw.n * static_cast<size_t>(kWidths[h]), 0.0f);
  const size_t i = (2 * 32 + 3) * 9 + 4;
  raw.head[1][i] = 0.9f;
  raw.head[2][3 * i + 0] = 0.5f;  // r = (π/2, 0, 0)
  raw.head[3][3 * i + 0] = 1.5f;  // u = 28 + 12 = 40
  raw.head[3][3 * i + 1] = -0.5f;  // v = 20 - 4 = 16
  raw.head[3][3 * i + 2] = 0.5f;  // Tz = 500 mm
  std::unique_ptr<PoseDecoder> decoder;
  REQUIRE(PoseDecoder::create(256, PostOptions(), &decoder).ok());
  const DecodeParams p = make_decode_params(DecodeMode::kOriginal, hololens2_pv_camera(), CameraParams(), 320, 124, 256, 256);
  std::vector<Detection> dets;
  REQUIRE(decoder->decode(raw.view(), p, &dets).ok());
  REQUIRE(dets.size() == 1);
  CHECK(dets[0].anchor == static_cast<int>(i));
  CHECK(dets[0].translation.x() == doctest::Approx((40 - 128) * 500.0 / 480 / 1000));
  CHECK(dets[0].translation.y() == doctest::Approx((16 - 128) * 500.0 / 480 / 1000));
  CHECK(dets[0].translation.z() == doctest::Approx(0.5));
  CHECK(dets[0].rotation.x() == doctest::Approx(1.5707963267948966));
  CHECK(dets[0].rotation_matrix(1, 2) == doctest::Approx(-1.0));
  // Box in frame pixels = input pixels + the crop offset (scale 1).
  CHECK(dets[0].box[0] == doctest::Approx(dets[0].box_input[0] + 320));
  CHECK(dets[0].box[1] == doctest::Approx(dets[0].box_input[1] + 124));
}

TEST_CASE("post: NaN everywhere decodes to nothing, without crashing") {
  Raw raw;
  raw.n = 12276;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int h = 0; h < 5; ++h) raw.head[h].assign(raw.n * static_cast<size_t>(kWidths[h]), nan);
  std::unique_ptr<PoseDecoder> decoder;
  REQUIRE(PoseDecoder::create(256, PostOptions(), &decoder).ok());
  std::vector<Detection> dets;
  const DecodeParams p = make_decode_params(DecodeMode::kConsistent, hololens2_pv_camera(), CameraParams(), 0, 0, 367, 256);
  REQUIRE(decoder->decode(raw.view(), p, &dets).ok());
  CHECK(dets.empty());
  // Finite scores but NaN heads: still nothing.
  for (auto& v : raw.head[1]) v = 0.9f;
  REQUIRE(decoder->decode(raw.view(), p, &dets).ok());
  CHECK(dets.empty());
}

TEST_CASE("post: decode rejects a wrong anchor count and null heads, options are checked") {
  std::unique_ptr<PoseDecoder> decoder;
  REQUIRE(PoseDecoder::create(256, PostOptions(), &decoder).ok());
  Raw raw;
  raw.n = 100;
  for (int h = 0; h < 5; ++h) raw.head[h].assign(raw.n * static_cast<size_t>(kWidths[h]), 0.0f);
  std::vector<Detection> dets;
  Status st = decoder->decode(raw.view(), DecodeParams(), &dets);
  CHECK_FALSE(st.ok());
  CHECK_MESSAGE(st.message().find("100 raw anchors, the 256x256 input has 12276") != std::string::npos, st.message());
  RawOutputs empty;
  empty.count = 12276;
  CHECK_FALSE(decoder->decode(empty, DecodeParams(), &dets).ok());
  PostOptions bad;
  bad.score_threshold = std::numeric_limits<float>::quiet_NaN();
  CHECK_FALSE(decoder->set_options(bad).ok());
  bad = PostOptions();
  bad.nms_iou = 0;
  CHECK_FALSE(decoder->set_options(bad).ok());
  bad = PostOptions();
  bad.max_detections = 0;
  CHECK_FALSE(PoseDecoder::create(256, bad, &decoder).ok());
}

TEST_CASE("post: Rodrigues round trip, tiny angles, and agreement with Eigen's AngleAxis") {
  auto rng = test::make_rng(204);
  for (int k = 0; k < 200; ++k) {
    const auto v = test::random_floats(rng, 3, -3.0f, 3.0f);
    Eigen::Vector3d r(v[0], v[1], v[2]);
    if (r.norm() > 3.1) r *= 3.1 / r.norm();
    const Eigen::Matrix3d m = rodrigues_to_matrix(r);
    CHECK((m * m.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    CHECK(m.determinant() == doctest::Approx(1.0));
    CHECK((matrix_to_rodrigues(m) - r).norm() < 1e-9);
  }
  const Eigen::Matrix3d tiny = rodrigues_to_matrix(Eigen::Vector3d(1e-14, 0, 0));
  CHECK((tiny - Eigen::Matrix3d::Identity()).norm() < 1e-13);
  CHECK(rodrigues_to_matrix(Eigen::Vector3d::Zero()) == Eigen::Matrix3d::Identity());
}

TEST_CASE("post: camera files (the original's form, errors naming what is wrong)") {
  CameraParams p;
  REQUIRE(parse_camera_text("687.7084133264314 688.8967461985196 435.87585657815976 242.48218786961218 1000 1.0\n", "c", &p).ok());
  CHECK(p.fx == doctest::Approx(687.7084133264314));
  CHECK(p.py == doctest::Approx(242.48218786961218));
  REQUIRE(parse_camera_text("480, 480, 128, 128", "c", &p).ok());
  CHECK(p.tz_scale == 1000);
  CHECK(p.image_scale == 1);
  CameraIntrinsics cam;
  REQUIRE(camera_from_params(p, &cam).ok());
  CHECK(cam.cx == 128);

  const auto error_of = [](const std::string& text) {
    CameraParams q;
    const Status st = parse_camera_text(text, "cam.txt", &q);
    CHECK_FALSE(st.ok());
    return st.message();
  };
  CHECK(error_of("480 480 128").find("py is missing") != std::string::npos);
  CHECK(error_of("480 480 128 128 1000").find("image_scale") != std::string::npos);
  CHECK(error_of("").find("0 values") != std::string::npos);
  CHECK(error_of("480 nan 128 128 1000 1").find("fy is not finite") != std::string::npos);
  CHECK(error_of("480 inf 128 128 1000 1").find("fy is not finite") != std::string::npos);
  CHECK(error_of("480 480 abc 128 1000 1").find("px is not a number") != std::string::npos);
  CHECK(error_of("-480 480 128 128 1000 1").find("fx must be positive") != std::string::npos);
  CHECK(error_of("480 480 128 128 0 1").find("tz_scale must be positive") != std::string::npos);
  CHECK(error_of("480 480 128 128 1000 1 7").find("more than 6") != std::string::npos);
  CHECK(error_of("480 480 128 128 1e999 1").find("tz_scale") != std::string::npos);
  REQUIRE(parse_camera_text("480 480 128 128 1000 0.5", "c", &p).ok());
  CHECK_FALSE(camera_from_params(p, &cam).ok());
  CHECK(read_camera_file("/nonexistent/camera.txt", &p).code() == StatusCode::kIoError);
  CameraIntrinsics bad = hololens2_pv_camera();
  bad.fx = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(check_camera(bad).ok());
}

TEST_CASE("post: decode parameters (focal-matched crop has depth scale 1, original mode is verbatim)") {
  const CameraIntrinsics cam = hololens2_pv_camera();
  const int side = focal_matched_crop(cam, 256);
  const DecodeParams d = make_decode_params(DecodeMode::kConsistent, cam, CameraParams(), 264, 68, side, 256);
  CHECK(d.depth_scale == doctest::Approx(1.0).epsilon(2e-3));
  CHECK(d.px == doctest::Approx(cam.cx - 264));
  CHECK(d.image_scale == doctest::Approx(256.0 / side));
  // A native-resolution 256 crop: the spec's ≈ 1.433 depth factor.
  const DecodeParams native = make_decode_params(DecodeMode::kConsistent, cam, CameraParams(), 320, 124, 256, 256);
  CHECK(native.depth_scale == doctest::Approx(1.433).epsilon(1e-3));
  const DecodeParams o = make_decode_params(DecodeMode::kOriginal, cam, CameraParams(), 320, 124, 256, 256);
  CHECK(o.fx == 480);
  CHECK(o.px == 128);
  CHECK(o.image_scale == 1);
  CHECK(o.depth_scale == 1);
  CHECK(o.hx_z == 0);
}

}  // namespace
}  // namespace egp

// The tracking crop and the One-Euro filter on synthetic sequences, and the 24-byte message.
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "platform/engine/pose_result.h"
#include "platform/post/decoder.h"
#include "platform/tracking/crop_tracker.h"
#include "platform/tracking/one_euro_filter.h"
#include "tests/support/test_random.h"

namespace egp {
namespace {

constexpr int kW = 896, kH = 504, kBase = 256;

bool inside(const CropRect& c, double x, double y) { return x >= c.x && x < c.x + c.size && y >= c.y && y < c.y + c.size; }

// A drill (a 120 px box) on a path; the "network" finds it only while its centre is inside the
// crop and at least 60% of it is visible, with some jitter in the box it reports.
struct Scene {
  double x, y;
  int seen = 0, frames = 0;
};

bool step(CropTracker& t, Scene& s, std::mt19937_64& rng, bool* detected_out = nullptr) {
  const CropRect c = t.next_crop(kW, kH, kBase);
  CHECK(c.x >= 0);
  CHECK(c.y >= 0);
  CHECK(c.x + c.size <= kW);
  CHECK(c.y + c.size <= kH);
  const double half = 60;
  const double vis_w = std::max(0.0, std::min(s.x + half, double(c.x + c.size)) - std::max(s.x - half, double(c.x)));
  const double vis_h = std::max(0.0, std::min(s.y + half, double(c.y + c.size)) - std::max(s.y - half, double(c.y)));
  const bool detected = inside(c, s.x, s.y) && vis_w * vis_h >= 0.6 * 4 * half * half;
  std::normal_distribution<double> jitter(0.0, 2.0);
  const float box[4] = {static_cast<float>(s.x - half + jitter(rng)), static_cast<float>(s.y - half + jitter(rng)),
                        static_cast<float>(s.x + half + jitter(rng)), static_cast<float>(s.y + half + jitter(rng))};
  t.update(detected, detected ? 0.9f : 0.1f, box, kW, kH, kBase);
  s.frames++;
  s.seen += detected;
  if (detected_out) *detected_out = detected;
  return detected;
}

TEST_CASE("tracking: the crop follows a drill that leaves the centre, the centre crop loses it") {
  for (int tracking = 0; tracking < 2; ++tracking) {
    auto rng = test::make_rng(301);
    TrackingOptions o;
    o.enabled = tracking != 0;
    CropTracker t(o);
    Scene s{448, 252};  // starts in the centre, then sweeps to the right edge and to the left one
    for (int f = 0; f < 40; ++f, s.x += 8) step(t, s, rng);        // -> 768
    for (int f = 0; f < 80; ++f, s.x -= 8) step(t, s, rng);        // -> 128
    for (int f = 0; f < 30; ++f, s.y += (f < 15 ? 5 : -5)) step(t, s, rng);
    const double rate = double(s.seen) / s.frames;
    if (tracking) {
      CHECK_MESSAGE(rate > 0.97, "tracking kept the drill in " << rate * 100 << "% of the frames");
    } else {
      CHECK_MESSAGE(rate < 0.5, "the centre crop kept it in " << rate * 100 << "% of the frames");
    }
  }
}

// Three misses lose a track, and the crop jumps to each detection (no smoothing to wait for).
TrackingOptions losing_after_three() {
  TrackingOptions o;
  o.lost_frames = 3;
  o.smoothing = 1.0f;
  return o;
}

TEST_CASE("tracking: falls back to the centre crop after lost_frames misses, not before") {
  CropTracker t(losing_after_three());
  const CropRect centre = centre_crop(kW, kH, kBase);
  const float box[4] = {650, 200, 750, 300};
  t.update(true, 0.8f, box, kW, kH, kBase);
  const CropRect tracked = t.next_crop(kW, kH, kBase);
  CHECK(tracked.x != centre.x);
  CHECK(inside(tracked, 700, 250));
  for (int miss = 1; miss <= 3; ++miss) {
    t.update(true, 0.3f, box, kW, kH, kBase);  // a score below min_score is a miss
    const CropRect c = t.next_crop(kW, kH, kBase);
    if (miss < 3) {
      CHECK(c.x == tracked.x);
      CHECK(t.tracking());
    } else {
      CHECK(c.x == centre.x);
      CHECK(c.y == centre.y);
      CHECK_FALSE(t.tracking());
    }
  }
  // A hit resets the miss count.
  t.update(true, 0.9f, box, kW, kH, kBase);
  t.update(false, 0.0f, nullptr, kW, kH, kBase);
  t.update(true, 0.9f, box, kW, kH, kBase);
  CHECK(t.misses() == 0);
}

TEST_CASE("tracking: without a track the crops scan the whole frame, and a drill at the border is found") {
  TrackingOptions o;
  CropTracker t(o);
  const int n = t.scan_length(kW, kH);
  CHECK(n == 4);  // the centre crop, then 504-px squares at x = 0, 196, 392
  std::vector<int> covered(kW * kH, 0);
  for (int k = 0; k < n; ++k) {
    const CropRect c = t.next_crop(kW, kH, kBase);
    REQUIRE(c.x >= 0);
    REQUIRE(c.y >= 0);
    REQUIRE(c.x + c.size <= kW);
    REQUIRE(c.y + c.size <= kH);
    if (k == 0) CHECK(c.x == centre_crop(kW, kH, kBase).x);
    for (int y = c.y; y < c.y + c.size; ++y)
      for (int x = c.x; x < c.x + c.size; ++x) covered[y * kW + x] = 1;
    t.update(false, 0.0f, nullptr, kW, kH, kBase);
  }
  int missing = 0;
  for (int v : covered) missing += v == 0;
  CHECK_MESSAGE(missing == 0, missing << " pixels no crop of the scan covers");
  CHECK(t.next_crop(kW, kH, kBase).x == centre_crop(kW, kH, kBase).x);  // the cycle starts again

  // A drill entering at the left edge: the centre crop never sees it, the scan finds it within
  // one cycle and the track then follows it from the crop that found it.
  auto rng = test::make_rng(302);
  for (int scan = 0; scan < 2; ++scan) {
    o.scan = scan != 0;
    CropTracker u(o);
    Scene s{70, 252};
    int first = -1;
    for (int f = 0; f < 12; ++f) {
      bool hit = false;
      step(u, s, rng, &hit);
      if (hit && first < 0) first = f;
    }
    if (scan) {
      CHECK_MESSAGE((first >= 0 && first < n), "first detection at frame " << first);
      CHECK(u.tracking());
      CHECK(inside(u.next_crop(kW, kH, kBase), 70, 252));
    } else {
      CHECK(first < 0);  // the centre crop alone loses a drill at the border
    }
  }
  o.scan = false;
  CHECK(CropTracker(o).scan_length(kW, kH) == 1);
  // A tall frame scans down its longer side.
  CHECK(CropTracker().scan_length(300, 700) == 5);  // centre + ceil(700 / 300) + 1 squares
}

TEST_CASE("tracking: after a track is lost the scan revisits the crop it was lost in, every other frame") {
  const TrackingOptions o = losing_after_three();
  CropTracker t(o);
  const int cover = t.scan_length(kW, kH);
  REQUIRE(cover == 4);
  const float box[4] = {760, 200, 880, 320};  // at the right edge
  t.update(true, 0.9f, box, kW, kH, kBase);
  const CropRect tracked = t.next_crop(kW, kH, kBase);
  for (int miss = 0; miss < 3; ++miss) t.update(false, 0.0f, nullptr, kW, kH, kBase);
  REQUIRE_FALSE(t.tracking());
  CHECK(t.scan_length(kW, kH) == 2 * cover);
  // centre, lost, square 0, lost, square 1, lost, square 2, lost, then the cycle again.
  std::vector<CropRect> cycle;
  for (int k = 0; k < 2 * cover + 1; ++k) {
    cycle.push_back(t.next_crop(kW, kH, kBase));
    t.update(false, 0.0f, nullptr, kW, kH, kBase);
  }
  const CropRect centre = centre_crop(kW, kH, kBase);
  CHECK(cycle[0].x == centre.x);
  CHECK(cycle[0].y == centre.y);
  for (int k = 1; k < 2 * cover; k += 2) {
    CHECK(cycle[k].x == tracked.x);
    CHECK(cycle[k].y == tracked.y);
    CHECK(cycle[k].size == tracked.size);
  }
  CHECK(cycle[2].x == 0);
  CHECK(cycle[2].size == kH);
  CHECK(cycle[6].x == kW - kH);
  CHECK(cycle[2 * cover].x == centre.x);
  // The drill back where it left is found within two frames of any point of the scan.
  for (int start = 0; start < 2 * cover; ++start) {
    CropTracker u(o);
    u.update(true, 0.9f, box, kW, kH, kBase);
    for (int miss = 0; miss < 3 + start; ++miss) u.update(false, 0.0f, nullptr, kW, kH, kBase);
    auto rng = test::make_rng(303 + start);
    Scene s{820, 260};
    int first = -1;
    for (int f = 0; f < 2 && first < 0; ++f) {
      bool hit = false;
      step(u, s, rng, &hit);
      if (hit) first = f;
    }
    CHECK_MESSAGE(first >= 0, "not found within two frames from scan step " << start);
  }
  // A new track, or reset(), forgets the lost crop.
  t.update(true, 0.9f, box, kW, kH, kBase);
  CHECK(t.tracking());
  for (int miss = 0; miss < 3; ++miss) t.update(false, 0.0f, nullptr, kW, kH, kBase);
  CHECK(t.scan_length(kW, kH) == 2 * cover);
  t.reset();
  CHECK(t.scan_length(kW, kH) == cover);
}

TEST_CASE("tracking: smoothing moves part of the way, the margin keeps the box inside") {
  TrackingOptions o;
  o.smoothing = 0.5f;
  o.margin = 0.0f;
  CropTracker t(o);
  // Box centred 40 px right of the centre crop's centre: half the way = 20 px.
  const CropRect c0 = centre_crop(kW, kH, kBase);
  const double cx = c0.x + 128.0, cy = c0.y + 128.0;
  const float near_box[4] = {static_cast<float>(cx + 40 - 30), static_cast<float>(cy - 30), static_cast<float>(cx + 40 + 30),
                             static_cast<float>(cy + 30)};
  t.update(true, 0.9f, near_box, kW, kH, kBase);
  CHECK(t.next_crop(kW, kH, kBase).x == c0.x + 20);
  CHECK(t.next_crop(kW, kH, kBase).y == c0.y);

  // A box at the crop's right edge with margin 0.1: pulled so that 25.6 px stay free.
  TrackingOptions m;
  m.smoothing = 0.1f;
  m.margin = 0.1f;
  CropTracker t2(m);
  const float edge_box[4] = {static_cast<float>(c0.x + 200), static_cast<float>(cy - 20), static_cast<float>(c0.x + 250),
                             static_cast<float>(cy + 20)};
  t2.update(true, 0.9f, edge_box, kW, kH, kBase);
  const CropRect c = t2.next_crop(kW, kH, kBase);
  CHECK(c.x + c.size - (c0.x + 250) >= 25);
  // Disabled: always the centre crop.
  TrackingOptions off;
  off.enabled = false;
  CropTracker t3(off);
  t3.update(true, 0.9f, edge_box, kW, kH, kBase);
  CHECK(t3.next_crop(kW, kH, kBase).x == c0.x);
}

TEST_CASE("tracking: adapt_size converges to the box side / (1 - 2 margin), within the frame") {
  TrackingOptions o;
  o.adapt_size = true;
  o.margin = 0.1f;
  o.smoothing = 0.5f;
  CropTracker t(o);
  const float box[4] = {300, 150, 450, 330};  // 150 x 180
  for (int i = 0; i < 30; ++i) t.update(true, 0.9f, box, kW, kH, kBase);
  CHECK(t.next_crop(kW, kH, kBase).size == 225);  // 180 / 0.8
  const float huge[4] = {0, 0, 890, 500};
  for (int i = 0; i < 30; ++i) t.update(true, 0.9f, huge, kW, kH, kBase);
  CHECK(t.next_crop(kW, kH, kBase).size == kH);
  CHECK_FALSE(check_tracking_options(TrackingOptions{true, 0.0f}).ok());
}

TEST_CASE("one-euro: a still pose stops jittering, a moving one lags little, rotation is filtered too") {
  auto rng = test::make_rng(302);
  std::normal_distribution<double> noise(0.0, 0.004);  // 4 mm
  std::normal_distribution<double> angle_noise(0.0, 0.02);  // ~1.1 degrees
  OneEuroOptions o;
  o.enabled = true;
  PoseFilter f(o);
  const Eigen::Vector3d r_true(0.3, -1.2, 0.5), t_true(0.05, -0.02, 0.5);
  double raw_err = 0, filt_err = 0, raw_rot = 0, filt_rot = 0;
  int count = 0;
  for (int k = 0; k < 300; ++k) {
    Eigen::Vector3d t = t_true + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    Eigen::Vector3d r = matrix_to_rodrigues(rodrigues_to_matrix(Eigen::Vector3d(angle_noise(rng), angle_noise(rng), angle_noise(rng))) *
                                            rodrigues_to_matrix(r_true));
    const Eigen::Vector3d t_raw = t, r_raw = r;
    f.filter(static_cast<int64_t>(k) * 33333333, &r, &t);
    if (k < 30) continue;
    raw_err += (t_raw - t_true).squaredNorm();
    filt_err += (t - t_true).squaredNorm();
    const Eigen::Matrix3d rt = rodrigues_to_matrix(r_true).transpose();
    raw_rot += std::pow(Eigen::AngleAxisd(rodrigues_to_matrix(r_raw) * rt).angle(), 2);
    filt_rot += std::pow(Eigen::AngleAxisd(rodrigues_to_matrix(r) * rt).angle(), 2);
    ++count;
  }
  CHECK_MESSAGE(filt_err < 0.25 * raw_err, "translation rms " << std::sqrt(filt_err / count) << " vs raw " << std::sqrt(raw_err / count));
  CHECK_MESSAGE(filt_rot < 0.25 * raw_rot, "rotation rms " << std::sqrt(filt_rot / count) << " vs raw " << std::sqrt(raw_rot / count));

  // A 0.5 m/s ramp: the speed-adaptive cutoff keeps the lag well below a fixed low-pass's.
  double lag_adaptive = 0, lag_fixed = 0;
  for (int beta_on = 0; beta_on < 2; ++beta_on) {
    OneEuroOptions p = o;
    p.beta_translation = beta_on ? 20.0 : 0.0;
    PoseFilter g(p);
    double lag = 0;
    for (int k = 0; k < 120; ++k) {
      Eigen::Vector3d r(0.1, 0.2, 0.3), t(0.5 * k / 30.0, 0, 0.5);
      g.filter(static_cast<int64_t>(k) * 33333333, &r, &t);
      lag = 0.5 * k / 30.0 - t.x();
    }
    (beta_on ? lag_adaptive : lag_fixed) = lag;
  }
  CHECK(lag_adaptive > 0);
  CHECK_MESSAGE(lag_adaptive < 0.3 * lag_fixed, "lag " << lag_adaptive << " m vs " << lag_fixed << " m with beta 0");
}

TEST_CASE("one-euro: the first sample, a gap or a non-increasing timestamp pass the pose through, disabled is a no-op") {
  OneEuroOptions o;
  o.enabled = true;
  PoseFilter f(o);
  Eigen::Vector3d r(0.1, 0.2, 0.3), t(1, 2, 3);
  f.filter(1000, &r, &t);
  CHECK(t == Eigen::Vector3d(1, 2, 3));
  CHECK((r - Eigen::Vector3d(0.1, 0.2, 0.3)).norm() < 1e-12);
  Eigen::Vector3d r2(0.1, 0.2, 0.3), t2(2, 2, 3);
  f.filter(1000, &r2, &t2);  // same timestamp: restart
  CHECK(t2.x() == 2);
  Eigen::Vector3d r3(0.1, 0.2, 0.3), t3(5, 2, 3);
  f.filter(1000 + 2'000'000'000LL, &r3, &t3);  // 2 s gap: restart
  CHECK(t3.x() == 5);
  Eigen::Vector3d r4(0.1, 0.2, 0.3), t4(6, 2, 3);
  f.filter(1000 + 2'033'000'000LL, &r4, &t4);
  CHECK(t4.x() < 6);
  CHECK(t4.x() > 5);
  OneEuroOptions off;
  PoseFilter g(off);
  Eigen::Vector3d r5(1, 1, 1), t5(7, 7, 7);
  g.filter(1, &r5, &t5);
  g.filter(2, &r5, &t5);
  CHECK(t5 == Eigen::Vector3d(7, 7, 7));
  OneEuroOptions bad = o;
  bad.min_cutoff = 0;
  CHECK_FALSE(check_one_euro_options(bad).ok());
  CHECK(one_euro_alpha(1.0, 1.0 / 30) == doctest::Approx(1.0 / (1.0 + 30.0 / (2 * 3.14159265358979))));
}

TEST_CASE("message: 24 bytes, 6 little-endian float32 (r rad, t m), zeros without a detection") {
  PoseResult r;
  r.detected = true;
  r.rotation = Eigen::Vector3d(0.5, -1.25, 3.0);
  r.translation = Eigen::Vector3d(0.1, -0.2, 0.45);
  const auto bytes = encode_pose_message(r);
  const uint8_t expected[24] = {0x00, 0x00, 0x00, 0x3F, 0x00, 0x00, 0xA0, 0xBF, 0x00, 0x00, 0x40, 0x40,
                                0xCD, 0xCC, 0xCC, 0x3D, 0xCD, 0xCC, 0x4C, 0xBE, 0x66, 0x66, 0xE6, 0x3E};
  for (int i = 0; i < 24; ++i) CHECK_MESSAGE(bytes[i] == expected[i], "byte " << i);
  float values[6];
  decode_pose_message(bytes.data(), values);
  CHECK(values[1] == -1.25f);
  CHECK(values[5] == 0.45f);
  r.detected = false;
  const auto zeros = encode_pose_message(r);
  for (uint8_t b : zeros) CHECK(b == 0);
}

}  // namespace
}  // namespace egp

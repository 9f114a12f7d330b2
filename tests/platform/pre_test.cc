// Pre-processing against its OpenCV twin (cvtColor + resize + arithmetic), per element within
// 1e-3, for every format, odd crops, padded strides and random sizes; and the frame checks.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "platform/pre/frame.h"
#include "platform/pre/preprocess.h"
#include "platform/pre/preprocess_ref_opencv.h"
#include "tests/platform/frame_gen.h"
#include "tests/support/test_random.h"

namespace egp {
namespace {

const PixelFormat kFormats[] = {PixelFormat::kNv12, PixelFormat::kI420, PixelFormat::kBgra8, PixelFormat::kBgr8,
                                PixelFormat::kRgb8};

bool is_yuv(PixelFormat f) { return f == PixelFormat::kNv12 || f == PixelFormat::kI420; }

struct Case {
  PixelFormat format;
  int width, height;
  int pad[3];
  CropRect crop;
  int out;
};

std::string describe(const Case& c) {
  return std::string(pixel_format_name(c.format)) + " " + std::to_string(c.width) + "x" + std::to_string(c.height) +
         " pad " + std::to_string(c.pad[0]) + "/" + std::to_string(c.pad[1]) + "/" + std::to_string(c.pad[2]) +
         " crop " + std::to_string(c.crop.size) + "@(" + std::to_string(c.crop.x) + "," + std::to_string(c.crop.y) +
         ") -> " + std::to_string(c.out);
}

// Runs both and returns the largest absolute difference.
double run_case(std::mt19937_64& rng, const Case& c, Preprocessor* pre) {
  test::OwnedFrame f = test::random_frame(rng, c.format, c.width, c.height, c.pad);
  const size_t n = 3 * static_cast<size_t>(c.out) * static_cast<size_t>(c.out);
  std::vector<float> ours(n, -99.0f), twin(n, 99.0f);
  Status st = pre->run(f.frame, c.crop, c.out, ours.data());
  REQUIRE_MESSAGE(st.ok(), describe(c) << ": " << st.to_string());
  st = preprocess_ref_opencv(f.frame, c.crop, c.out, Normalization(), twin.data());
  REQUIRE_MESSAGE(st.ok(), describe(c) << ": " << st.to_string());
  double worst = 0;
  for (size_t i = 0; i < n; ++i) worst = std::max(worst, static_cast<double>(std::fabs(ours[i] - twin[i])));
  return worst;
}

Case random_case(std::mt19937_64& rng, PixelFormat format) {
  Case c;
  c.format = format;
  c.width = test::random_int(rng, 1, 320);
  c.height = test::random_int(rng, 1, 240);
  if (is_yuv(format)) {
    c.width = std::max(2, c.width & ~1);
    c.height = std::max(2, c.height & ~1);
  }
  for (int& p : c.pad) p = test::random_int(rng, 0, 2) == 0 ? 0 : test::random_int(rng, 1, 41);
  const int shorter = std::min(c.width, c.height);
  c.crop.size = test::random_int(rng, 1, shorter);
  c.crop.x = test::random_int(rng, 0, c.width - c.crop.size);
  c.crop.y = test::random_int(rng, 0, c.height - c.crop.size);
  static const int kOuts[] = {1, 2, 7, 32, 64, 128, 256};
  c.out = test::random_int(rng, 0, 3) == 0 ? test::random_int(rng, 1, 300) : kOuts[test::random_int(rng, 0, 6)];
  return c;
}

TEST_CASE("pre: matches the OpenCV twin on random frames, crops, strides and sizes, every format") {
  auto rng = test::make_rng(101);
  Preprocessor pre;  // one instance throughout: its buffers grow and shrink between cases
  for (PixelFormat format : kFormats) {
    for (int i = 0; i < 60; ++i) {
      const Case c = random_case(rng, format);
      const double worst = run_case(rng, c, &pre);
      CHECK_MESSAGE(worst <= 1e-3, describe(c) << ": max |ours - twin| = " << worst);
    }
  }
}

TEST_CASE("pre: matches the twin on the camera cases (896x504 PV frame, every scale regime)") {
  auto rng = test::make_rng(102);
  Preprocessor pre;
  const int no_pad[3] = {0, 0, 0};
  const int pad[3] = {64, 64, 32};
  struct Fixed {
    int w, h, crop, out;
  };
  const Fixed fixed[] = {
      {896, 504, 367, 256},  // focal-matched crop (HL2 PV camera)
      {896, 504, 256, 256},  // the original's native-resolution centre crop (scale 1)
      {896, 504, 504, 256},  // the whole frame height
      {896, 504, 512 - 8, 128},  // strong reduction (> 2x: tap-pair conversion)
      {640, 480, 128, 256},  // enlargement
      {1280, 960, 512, 256},  // exactly 2x
  };
  for (PixelFormat format : kFormats) {
    for (const Fixed& x : fixed) {
      for (int padded = 0; padded < 2; ++padded) {
        Case c;
        c.format = format;
        c.width = x.w;
        c.height = x.h;
        std::copy(padded ? pad : no_pad, (padded ? pad : no_pad) + 3, c.pad);
        c.crop = centre_crop(x.w, x.h, x.crop);
        c.crop.x += padded;  // odd offsets too: the chroma phase changes
        c.out = x.out;
        const double worst = run_case(rng, c, &pre);
        CHECK_MESSAGE(worst <= 1e-3, describe(c) << ": max |ours - twin| = " << worst);
      }
    }
  }
}

TEST_CASE("pre: output layout is NHWC RGB and normalized with the ImageNet mean/std") {
  // A uniform BGR frame (B=10, G=128, R=250) must give the same normalized RGB everywhere.
  const int w = 40, h = 30;
  std::vector<uint8_t> px(static_cast<size_t>(w * h * 3));
  for (size_t i = 0; i < px.size(); i += 3) {
    px[i] = 10;
    px[i + 1] = 128;
    px[i + 2] = 250;
  }
  Frame f;
  REQUIRE(make_frame(PixelFormat::kBgr8, w, h, 0, px.data(), px.size(), &f).ok());
  Preprocessor pre;
  std::vector<float> out(3 * 16 * 16);
  REQUIRE(pre.run(f, centre_crop(w, h, 30), 16, out.data()).ok());
  const float want[3] = {(250 / 255.0f - 0.485f) / 0.229f, (128 / 255.0f - 0.456f) / 0.224f, (10 / 255.0f - 0.406f) / 0.225f};
  for (size_t i = 0; i < out.size(); ++i) CHECK(out[i] == doctest::Approx(want[i % 3]).epsilon(1e-5));
}

TEST_CASE("pre: NV12 conversion is BT.601 video range (known colours)") {
  // Y=16 U=V=128 is black, Y=235 white; Y=81 U=90 V=240 is BT.601 red.
  struct Known {
    uint8_t y, u, v;
    int r, g, b;
  };
  const Known known[] = {{16, 128, 128, 0, 0, 0}, {235, 128, 128, 255, 255, 255}, {81, 90, 240, 255, 0, 0}};
  for (const Known& k : known) {
    std::vector<uint8_t> buf(2 * 2 + 2, 0);
    std::fill(buf.begin(), buf.begin() + 4, k.y);
    buf[4] = k.u;
    buf[5] = k.v;
    Frame f;
    REQUIRE(make_frame(PixelFormat::kNv12, 2, 2, 0, buf.data(), buf.size(), &f).ok());
    Normalization unit;  // out = v/255 exactly
    for (int c = 0; c < 3; ++c) {
      unit.mean[c] = 0;
      unit.std[c] = 1;
    }
    Preprocessor pre(unit);
    float out[3];
    REQUIRE(pre.run(f, CropRect{0, 0, 1}, 1, out).ok());
    CHECK(std::abs(std::lround(out[0] * 255) - k.r) <= 1);
    CHECK(std::abs(std::lround(out[1] * 255) - k.g) <= 1);
    CHECK(std::abs(std::lround(out[2] * 255) - k.b) <= 1);
  }
}

TEST_CASE("pre: bad frames and crops are errors that name the problem") {
  Preprocessor pre;
  std::vector<float> out(3 * 8 * 8);
  std::vector<uint8_t> buf(896 * 504 * 3 / 2);
  Frame ok;
  REQUIRE(make_frame(PixelFormat::kNv12, 896, 504, 0, buf.data(), buf.size(), &ok).ok());

  const auto expect_error = [&](const Frame& f, const CropRect& crop, const char* needle) {
    const Status st = pre.run(f, crop, 8, out.data());
    CHECK_FALSE(st.ok());
    CHECK_MESSAGE(st.message().find(needle) != std::string::npos, st.message());
  };
  Frame odd = ok;
  odd.width = 895;
  expect_error(odd, CropRect{0, 0, 8}, "even width and height");
  Frame odd_h = ok;
  odd_h.height = 503;
  expect_error(odd_h, CropRect{0, 0, 8}, "even");
  Frame null_uv = ok;
  null_uv.planes[1] = nullptr;
  expect_error(null_uv, CropRect{0, 0, 8}, "UV plane: the pointer is null");
  Frame short_stride = ok;
  short_stride.strides[0] = 800;
  expect_error(short_stride, CropRect{0, 0, 8}, "stride 800 is less than");
  Frame small = ok;
  small.plane_bytes[1] = 1000;
  expect_error(small, CropRect{0, 0, 8}, "UV plane: needs");
  expect_error(ok, CropRect{890, 0, 8}, "does not lie inside");
  expect_error(ok, CropRect{0, 0, 0}, "does not lie inside");
  expect_error(ok, CropRect{-1, 0, 8}, "does not lie inside");
  Frame zero = ok;
  zero.width = 0;
  expect_error(zero, CropRect{0, 0, 1}, "width and height must be");
  Frame bad_format = ok;
  bad_format.format = static_cast<PixelFormat>(42);
  expect_error(bad_format, CropRect{0, 0, 1}, "unknown pixel format");
  CHECK_FALSE(pre.run(ok, CropRect{0, 0, 8}, 8, nullptr).ok());
  CHECK_FALSE(pre.run(ok, CropRect{0, 0, 8}, 0, out.data()).ok());

  // make_frame: a buffer of the wrong size, odd NV12, strides below the row.
  Frame f;
  Status st = make_frame(PixelFormat::kNv12, 896, 504, 0, buf.data(), buf.size() - 1, &f);
  CHECK_FALSE(st.ok());
  CHECK_MESSAGE(st.message().find("needs 677376 bytes, the buffer has 677375") != std::string::npos, st.message());
  st = make_frame(PixelFormat::kNv12, 895, 504, 0, buf.data(), buf.size(), &f);
  CHECK_FALSE(st.ok());
  st = make_frame(PixelFormat::kBgra8, 100, 10, 399, buf.data(), buf.size(), &f);
  CHECK_FALSE(st.ok());
  CHECK_MESSAGE(st.message().find("stride 399 is less than the row's 400 bytes") != std::string::npos, st.message());
  st = make_frame(PixelFormat::kBgr8, 10, 10, 0, nullptr, 300, &f);
  CHECK_FALSE(st.ok());
  st = make_frame(PixelFormat::kI420, 10, 10, 11, buf.data(), buf.size(), &f);
  CHECK_FALSE(st.ok());
}

TEST_CASE("pre: make_frame lays planes out back to back") {
  std::vector<uint8_t> buf(1000 * 100);
  Frame f;
  REQUIRE(make_frame(PixelFormat::kI420, 64, 32, 80, buf.data(), buf.size(), &f).ok());
  CHECK(f.planes[1] == buf.data() + 80 * 32);
  CHECK(f.planes[2] == buf.data() + 80 * 32 + 40 * 16);
  CHECK(f.strides[1] == 40);
  REQUIRE(make_frame(PixelFormat::kNv12, 64, 32, 0, buf.data(), buf.size(), &f).ok());
  CHECK(f.planes[1] == buf.data() + 64 * 32);
  CHECK(f.strides[1] == 64);
  size_t bytes = 0;
  REQUIRE(contiguous_frame_bytes(PixelFormat::kBgra8, 7, 3, 0, &bytes).ok());
  CHECK(bytes == 7 * 4 * 3);
  PixelFormat p;
  CHECK(parse_pixel_format("i420", &p));
  CHECK(p == PixelFormat::kI420);
  CHECK_FALSE(parse_pixel_format("yuy2", &p));
}

TEST_CASE("pre: centre_crop matches the original's offsets") {
  const CropRect c = centre_crop(896, 504, 256);
  CHECK(c.x == 320);
  CHECK(c.y == 124);
  CHECK(c.size == 256);
  CHECK(centre_crop(896, 504, 1000).size == 504);
}

}  // namespace
}  // namespace egp

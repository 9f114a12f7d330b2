// maxpool2d_zero: every available ISA against maxpool2d_zero_ref. Exact (no arithmetic), and
// NaN where the reference has NaN.
#include <algorithm>
#include <limits>

#include "kernels/kernel_table.h"
#include "tests/kernels/kernel_test_util.h"

namespace egp::test {
namespace {

using kernels::KernelTable;
using kernels::MaxPoolParams;

size_t in_size(const MaxPoolParams& p) {
  return static_cast<size_t>(p.in_h) * static_cast<size_t>(p.in_w) * static_cast<size_t>(p.channels);
}
size_t out_size(const MaxPoolParams& p) {
  return static_cast<size_t>(p.out_h) * static_cast<size_t>(p.out_w) * static_cast<size_t>(p.channels);
}

std::vector<float> pool_ref(const MaxPoolParams& p, const std::vector<float>& x) {
  std::vector<float> y(out_size(p));
  kernels::maxpool2d_zero_ref(p, x.data(), y.data(), 0, p.out_h);
  return y;
}

void check_all_isas(const MaxPoolParams& p, const std::vector<float>& x) {
  INFO("in " << p.in_h << "x" << p.in_w << "x" << p.channels << " kernel " << p.kernel_h << "x" << p.kernel_w
             << " stride " << p.stride_h << "x" << p.stride_w << " pad " << p.pad_top << "," << p.pad_left
             << " out " << p.out_h << "x" << p.out_w);
  const std::vector<float> want = pool_ref(p, x);
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    GuardedBuffer in(x), out(out_size(p));
    t->maxpool2d_zero(p, in.data(), out.data(), 0, p.out_h);
    expect_close(out.data(), want.data(), want.size(), kExact, "maxpool2d_zero");
  }
}

TEST_CASE("maxpool2d_zero: all-negative input gives 0 in padded windows") {
  // 4x4 input -1..-16, 3x3 stride 2 TF-SAME (pads 0 before, 1 after). Zero padding gives
  // (-1, 0, 0, 0); XNNPACK's -inf padding would give (-1, -3, -9, -11).
  std::vector<float> x(16);
  for (int i = 0; i < 16; ++i) x[static_cast<size_t>(i)] = -1.0f - static_cast<float>(i);
  const MaxPoolParams p = kernels::maxpool_params_same(4, 4, 1, 3, 3, 2, 2);
  REQUIRE(p.out_h == 2);
  REQUIRE(p.out_w == 2);
  REQUIRE(p.pad_top == 0);
  REQUIRE(p.pad_left == 0);
  const std::vector<float> expected = {-1.0f, 0.0f, 0.0f, 0.0f};
  expect_close(pool_ref(p, x), expected, kExact, "ref");
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    GuardedBuffer in(x), out(4);
    t->maxpool2d_zero(p, in.data(), out.data(), 0, 2);
    expect_close(out.to_vector(), expected, kExact, "optimized");
  }
  // Odd size: 5x5, pads (1, 1): every border window is padded.
  std::vector<float> x5(25 * 3, -2.0f);
  const MaxPoolParams p5 = kernels::maxpool_params_same(5, 5, 3, 3, 3, 2, 2);
  REQUIRE(p5.pad_top == 1);
  const std::vector<float> want5 = pool_ref(p5, x5);
  for (size_t i = 0; i < want5.size(); ++i) {
    const size_t pixel = i / 3;
    const bool center = pixel == 4;  // out (1, 1) covers rows/cols 1..3, all inside
    CHECK(want5[i] == (center ? -2.0f : 0.0f));
  }
  check_all_isas(p5, x5);
}

TEST_CASE("maxpool2d_zero: SAME helper matches the TF rule") {
  for (int in = 1; in <= 20; ++in) {
    for (int k : {1, 2, 3, 5}) {
      for (int s : {1, 2}) {
        const MaxPoolParams p = kernels::maxpool_params_same(in, in + 1, 1, k, k, s, s);
        const int out = (in + s - 1) / s;
        const int total = std::max((out - 1) * s + k - in, 0);
        CHECK(p.out_h == out);
        CHECK(p.pad_top == total / 2);
        const int out_w = (in + 1 + s - 1) / s;
        CHECK(p.out_w == out_w);
        CHECK(p.pad_left == std::max((out_w - 1) * s + k - (in + 1), 0) / 2);
      }
    }
  }
  const MaxPoolParams e = kernels::maxpool_params_explicit(8, 9, 4, 3, 3, 2, 2, 0, 1, 1, 2);
  CHECK(e.out_h == (8 + 0 + 1 - 3) / 2 + 1);
  CHECK(e.out_w == (9 + 1 + 2 - 3) / 2 + 1);
  CHECK(e.pad_left == 1);
}

TEST_CASE("maxpool2d_zero: random shapes with kernels 1 2 3 5 strides 1 2 and every padding kind") {
  auto rng = make_rng(501);
  const int sizes[] = {1, 2, 3, 4, 5, 7, 8, 9, 16, 17};
  struct Pads {
    int top, left, bottom, right;
  };
  const Pads pad_kinds[] = {{0, 0, 0, 0}, {0, 0, 1, 1}, {1, 1, 1, 1}, {1, 1, 2, 2}, {0, 1, 1, 0}, {2, 2, 2, 2}};
  for (int rep = 0; rep < 400; ++rep) {
    const int kh = std::vector<int>{1, 2, 3, 5}[static_cast<size_t>(random_int(rng, 0, 3))];
    const int kw = rep % 4 == 0 ? std::vector<int>{1, 3, 5}[static_cast<size_t>(random_int(rng, 0, 2))] : kh;
    const int sh = random_int(rng, 1, 2);
    const int sw = rep % 5 == 0 ? 3 - sh : sh;
    const int in_h = sizes[random_int(rng, 0, 9)];
    const int in_w = sizes[random_int(rng, 0, 9)];
    const int c = edge_channels()[static_cast<size_t>(random_int(rng, 0, static_cast<int>(edge_channels().size()) - 1))];
    MaxPoolParams p;
    if (rep % 3 == 0) {
      p = kernels::maxpool_params_same(in_h, in_w, c, kh, kw, sh, sw);
    } else {
      const Pads& pd = pad_kinds[random_int(rng, 0, 5)];
      if (in_h + pd.top + pd.bottom < kh || in_w + pd.left + pd.right < kw) continue;
      p = kernels::maxpool_params_explicit(in_h, in_w, c, kh, kw, sh, sw, pd.top, pd.left, pd.bottom, pd.right);
    }
    // Mostly negative values make the zero padding visible in the result.
    check_all_isas(p, random_floats(rng, in_size(p), -3.0f, 1.0f));
  }
}

TEST_CASE("maxpool2d_zero: windows entirely in the padding give 0") {
  auto rng = make_rng(502);
  // kernel 1 with pad 1: the border outputs see only padding.
  const MaxPoolParams p = kernels::maxpool_params_explicit(3, 4, 5, 1, 1, 1, 1, 1, 1, 1, 1);
  REQUIRE(p.out_h == 5);
  const std::vector<float> x = random_floats(rng, in_size(p), -3.0f, -1.0f);
  const std::vector<float> want = pool_ref(p, x);
  CHECK(want[0] == 0.0f);
  check_all_isas(p, x);
}

TEST_CASE("maxpool2d_zero: the network's BiFPN pools and the EfficientNet stem shapes") {
  auto rng = make_rng(503);
  // 3x3 s2 SAME on the BiFPN levels (64 channels) and on odd sizes.
  for (int s : {128, 64, 32, 16, 8, 4, 2, 1, 33, 7, 3}) {
    for (int c : {64, 40, 3}) {
      const MaxPoolParams p = kernels::maxpool_params_same(s, s, c, 3, 3, 2, 2);
      check_all_isas(p, random_floats(rng, in_size(p)));
    }
  }
}

TEST_CASE("maxpool2d_zero: row ranges stitch to the full call and write only their rows") {
  auto rng = make_rng(504);
  const MaxPoolParams p = kernels::maxpool_params_same(33, 20, 67, 3, 3, 2, 2);
  const std::vector<float> x = random_floats(rng, in_size(p));
  const std::vector<float> want = pool_ref(p, x);
  const size_t row = static_cast<size_t>(p.out_w) * static_cast<size_t>(p.channels);
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    GuardedBuffer in(x), stitched(out_size(p));
    for_random_ranges(rng, static_cast<size_t>(p.out_h), [&](size_t b, size_t e) {
      t->maxpool2d_zero(p, in.data(), stitched.data(), static_cast<int>(b), static_cast<int>(e));
    });
    expect_close(stitched.to_vector(), want, kExact, "stitched");
    GuardedBuffer part(out_size(p));
    t->maxpool2d_zero(p, in.data(), part.data(), 3, 7);
    std::vector<float> want_part(out_size(p), GuardedBuffer::kSentinel);
    std::copy(want.begin() + 3 * row, want.begin() + 7 * row, want_part.begin() + 3 * row);
    expect_close(part.to_vector(), want_part, kExact, "rows [3, 7)");
  }
}

TEST_CASE("maxpool2d_zero: NaN propagates and infinities survive") {
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int c : {1, 5, 16, 17, 64, 67}) {
    // The 3x3 s2 SAME pool (the SIMD twins' fast path) and general windows.
    const MaxPoolParams configs[] = {kernels::maxpool_params_same(6, 7, c, 3, 3, 2, 2),
                                     kernels::maxpool_params_explicit(6, 7, c, 3, 3, 2, 2, 1, 1, 1, 1),
                                     kernels::maxpool_params_explicit(6, 7, c, 5, 5, 1, 1, 2, 2, 2, 2),
                                     kernels::maxpool_params_explicit(6, 7, c, 2, 3, 1, 2, 0, 1, 1, 0)};
    for (const MaxPoolParams& p : configs) {
      std::vector<float> x(in_size(p), -inf);
      auto at = [&](int y, int xx, int ch) -> float& {
        return x[(static_cast<size_t>(y) * 7 + static_cast<size_t>(xx)) * static_cast<size_t>(c) + static_cast<size_t>(ch)];
      };
      at(0, 0, 0) = nan;      // first cell of the first window
      at(2, 3, c - 1) = nan;  // shared by several windows
      at(4, 4, c / 2) = inf;
      const std::vector<float> want = pool_ref(p, x);
      CHECK(std::isnan(want[0]));
      check_all_isas(p, x);
    }
    // In the SAME pool, out (0, 1), channel 0 covers rows 0-2, cols 1-3: real cells, all -inf (with
    // one channel, the NaN at (2, 3) is in this window too).
    if (c > 1) CHECK(pool_ref(configs[0], std::vector<float>(in_size(configs[0]), -inf))[static_cast<size_t>(c)] == -inf);
  }
}

}  // namespace
}  // namespace egp::test

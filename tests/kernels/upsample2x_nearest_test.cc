// upsample2x_nearest: every available ISA against upsample2x_nearest_ref. Exact (a copy).
#include <algorithm>
#include <cstddef>
#include <limits>

#include "kernels/kernel_table.h"
#include "tests/kernels/kernel_test_util.h"

namespace egp::test {
namespace {

using kernels::KernelTable;
using kernels::Upsample2xParams;

Upsample2xParams params_for(int out_h, int out_w, int c) {
  Upsample2xParams p{};
  p.out_h = out_h;
  p.out_w = out_w;
  p.in_h = (out_h + 1) / 2;
  p.in_w = (out_w + 1) / 2;
  p.channels = c;
  return p;
}

size_t in_size(const Upsample2xParams& p) {
  return static_cast<size_t>(p.in_h) * static_cast<size_t>(p.in_w) * static_cast<size_t>(p.channels);
}
size_t out_size(const Upsample2xParams& p) {
  return static_cast<size_t>(p.out_h) * static_cast<size_t>(p.out_w) * static_cast<size_t>(p.channels);
}

std::vector<float> upsample_ref(const Upsample2xParams& p, const std::vector<float>& x) {
  std::vector<float> y(out_size(p));
  kernels::upsample2x_nearest_ref(p, x.data(), y.data(), 0, p.out_h);
  return y;
}

TEST_CASE("upsample2x_nearest: the reference is the nearest-neighbour definition") {
  // 2x2x1 -> 4x4x1, checked against values written out by hand.
  const std::vector<float> x = {1.0f, 2.0f, 3.0f, 4.0f};
  Upsample2xParams p = params_for(4, 4, 1);
  const std::vector<float> expected = {1, 1, 2, 2, 1, 1, 2, 2, 3, 3, 4, 4, 3, 3, 4, 4};
  expect_close(upsample_ref(p, x), expected, kExact, "ref");
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    GuardedBuffer in(x), out(16);
    t->upsample2x_nearest(p, in.data(), out.data(), 0, 4);
    expect_close(out.to_vector(), expected, kExact, "optimized");
  }
}

TEST_CASE("upsample2x_nearest: every ISA matches the reference for even and odd sizes and edge channels") {
  auto rng = make_rng(601);
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    for (int c : edge_channels()) {
      for (int oh : {1, 2, 3, 4, 5, 8, 9}) {
        for (int ow : {oh, oh + 1}) {  // odd and even widths with odd and even heights
        const Upsample2xParams p = params_for(oh, ow, c);
        INFO("out " << oh << "x" << ow << "x" << c);
        const std::vector<float> x = random_floats(rng, in_size(p));
        GuardedBuffer in(x), out(out_size(p));
        t->upsample2x_nearest(p, in.data(), out.data(), 0, oh);
        expect_close(out.data(), upsample_ref(p, x).data(), out_size(p), kExact, "upsample");
        }
      }
    }
  }
}

TEST_CASE("upsample2x_nearest: BiFPN shapes with stitched row ranges starting at odd rows") {
  auto rng = make_rng(602);
  for (int s : {4, 8, 16, 32, 64, 128}) {
    const Upsample2xParams p = params_for(s, s, 64);
    const std::vector<float> x = random_floats(rng, in_size(p));
    const std::vector<float> want = upsample_ref(p, x);
    for (const KernelTable* t : available_tables()) {
      INFO("isa " << std::string(t->name) << " out " << s);
      GuardedBuffer in(x), stitched(out_size(p));
      for_random_ranges(rng, static_cast<size_t>(s), [&](size_t b, size_t e) {
        t->upsample2x_nearest(p, in.data(), stitched.data(), static_cast<int>(b), static_cast<int>(e));
      });
      expect_close(stitched.data(), want.data(), want.size(), kExact, "stitched");
      // A single odd row alone must not read the (unwritten) row above it.
      GuardedBuffer one(out_size(p));
      t->upsample2x_nearest(p, in.data(), one.data(), 1, 2);
      const size_t row = static_cast<size_t>(s) * 64;
      std::vector<float> want_one(out_size(p), GuardedBuffer::kSentinel);
      std::copy(want.begin() + static_cast<std::ptrdiff_t>(row), want.begin() + static_cast<std::ptrdiff_t>(2 * row),
                want_one.begin() + static_cast<std::ptrdiff_t>(row));
      expect_close(one.to_vector(), want_one, kExact, "row 1 alone");
    }
  }
}

TEST_CASE("upsample2x_nearest: special values are copied bit for bit") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> x = {nan, inf, -inf, -0.0f, 1e-45f};
  const Upsample2xParams p = params_for(2, 2, 5);
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    GuardedBuffer in(x), out(20);
    t->upsample2x_nearest(p, in.data(), out.data(), 0, 2);
    for (size_t px = 0; px < 4; ++px) {
      CHECK(std::isnan(out[px * 5 + 0]));
      CHECK(out[px * 5 + 1] == inf);
      CHECK(out[px * 5 + 2] == -inf);
      CHECK(std::signbit(out[px * 5 + 3]));
      CHECK(out[px * 5 + 4] == 1e-45f);
    }
  }
}

}  // namespace
}  // namespace egp::test

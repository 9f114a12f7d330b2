// global_average_pool: every available ISA against global_average_pool_ref (double accumulation).
// Tolerance: |got - ref| <= 5e-7 * mean_p |x[p, c]| + 2e-7 * |ref| (blocked float sums with a
// compensated total over up to 128 x 128 pixels; the bound is relative to the magnitude summed,
// not to the mean, which may cancel to ~0).
#include <cmath>
#include <limits>

#include "kernels/kernel_table.h"
#include "tests/kernels/kernel_test_util.h"

namespace egp::test {
namespace {

using kernels::KernelTable;

void check_pool(const KernelTable& t, const std::vector<float>& x, size_t pixels, int c, int c_begin, int c_end) {
  GuardedBuffer gx(x), out(static_cast<size_t>(c));
  t.global_average_pool(gx.data(), pixels, c, out.data(), c_begin, c_end);
  std::vector<float> want(static_cast<size_t>(c), GuardedBuffer::kSentinel);
  kernels::global_average_pool_ref(x.data(), pixels, c, want.data(), c_begin, c_end);
  for (int ch = 0; ch < c; ++ch) {
    double mean_abs = 0.0;
    for (size_t p = 0; p < pixels; ++p) mean_abs += std::fabs(x[p * static_cast<size_t>(c) + static_cast<size_t>(ch)]);
    mean_abs /= static_cast<double>(pixels);
    const bool inside = ch >= c_begin && ch < c_end;
    const Tolerance tol = inside ? Tolerance{5e-7 * mean_abs, 2e-7} : kExact;
    INFO("channel " << ch << " of " << c << ", pixels " << pixels << ", range [" << c_begin << ", " << c_end << ")");
    expect_close(&out[static_cast<size_t>(ch)], &want[static_cast<size_t>(ch)], 1, tol, "global_average_pool");
  }
}

TEST_CASE("global_average_pool: every ISA matches the reference for edge channel and pixel counts") {
  auto rng = make_rng(401);
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    for (int c : edge_channels()) {
      for (size_t pixels : {size_t{1}, size_t{2}, size_t{3}, size_t{4}, size_t{9}, size_t{64}, size_t{257}}) {
        const std::vector<float> x = random_floats(rng, pixels * static_cast<size_t>(c));
        check_pool(*t, x, pixels, c, 0, c);
      }
    }
  }
}

TEST_CASE("global_average_pool: channel ranges and the network's SE shapes") {
  auto rng = make_rng(402);
  struct Shape {
    size_t pixels;
    int c;
  };
  // EfficientNet-B0 SE inputs at 256x256: 128^2 x 32/96, 64^2 x 144, 32^2 x 240, 16^2 x 480, 8^2 x 1152.
  const Shape shapes[] = {{128 * 128, 32}, {128 * 128, 96}, {64 * 64, 144}, {32 * 32, 240}, {16 * 16, 480}, {8 * 8, 1152}};
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    for (const Shape& s : shapes) {
      const std::vector<float> x = random_floats(rng, s.pixels * static_cast<size_t>(s.c), -4.0f, 4.0f);
      check_pool(*t, x, s.pixels, s.c, 0, s.c);
      const int b = random_int(rng, 0, s.c);
      check_pool(*t, x, s.pixels, s.c, b, random_int(rng, b, s.c));
    }
  }
}

TEST_CASE("global_average_pool: a non-negative input keeps full relative accuracy") {
  // Swish outputs are mostly positive: here the tolerance is relative to the mean itself.
  auto rng = make_rng(403);
  const size_t pixels = 128 * 128;
  const int c = 33;
  const std::vector<float> x = random_floats(rng, pixels * c, 0.0f, 5.0f);
  std::vector<float> want(c);
  kernels::global_average_pool_ref(x.data(), pixels, c, want.data(), 0, c);
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    GuardedBuffer gx(x), out(c);
    t->global_average_pool(gx.data(), pixels, c, out.data(), 0, c);
    expect_close(out.data(), want.data(), c, Tolerance{0.0, 3e-7}, "global_average_pool positive");
  }
}

TEST_CASE("global_average_pool: NaN and infinity propagate") {
  const float inf = std::numeric_limits<float>::infinity();
  const int c = 19;
  const size_t pixels = 5;
  std::vector<float> x(pixels * c, 1.0f);
  x[2 * c + 0] = std::numeric_limits<float>::quiet_NaN();
  x[3 * c + 17] = inf;
  x[0 * c + 18] = inf;
  x[4 * c + 18] = -inf;
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    GuardedBuffer gx(x), out(c);
    t->global_average_pool(gx.data(), pixels, c, out.data(), 0, c);
    CHECK(std::isnan(out[0]));
    CHECK(out[17] == inf);
    CHECK(std::isnan(out[18]));
    CHECK(out[1] == 1.0f);
  }
}

}  // namespace
}  // namespace egp::test

// swish: every available ISA against swish_ref.
// Tolerance: |got - ref| <= 4e-7 * |ref| + 1e-36 (about 3.4 float ulps; the absolute floor covers
// the inputs below -88, where the twins return 0 and the true value is below 6e-37).
#include <cfloat>
#include <limits>

#include "kernels/kernel_table.h"
#include "tests/kernels/kernel_test_util.h"

namespace egp::test {
namespace {

using kernels::KernelTable;

constexpr Tolerance kSwishTol{1e-36, 4e-7};

std::vector<float> swish_ref_of(const std::vector<float>& x) {
  std::vector<float> y(x.size());
  kernels::swish_ref(x.data(), y.data(), 0, x.size());
  return y;
}

TEST_CASE("swish: every ISA matches the reference at every edge length") {
  auto rng = make_rng(101);
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    for (size_t n : edge_lengths()) {
      INFO("n " << n);
      const std::vector<float> x = random_floats(rng, n, -12.0f, 12.0f);
      GuardedBuffer in(x);
      GuardedBuffer out(n);
      t->swish(in.data(), out.data(), 0, n);
      expect_close(out.data(), swish_ref_of(x).data(), n, kSwishTol, "swish");
    }
  }
}

TEST_CASE("swish: a sub-range writes only its own elements") {
  auto rng = make_rng(102);
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    for (int rep = 0; rep < 50; ++rep) {
      const size_t n = static_cast<size_t>(random_int(rng, 1, 300));
      const size_t begin = static_cast<size_t>(random_int(rng, 0, static_cast<int>(n)));
      const size_t end = static_cast<size_t>(random_int(rng, static_cast<int>(begin), static_cast<int>(n)));
      INFO("n " << n << " range [" << begin << ", " << end << ")");
      const std::vector<float> x = random_floats(rng, n, -10.0f, 10.0f);
      GuardedBuffer in(x);
      GuardedBuffer out(n);
      t->swish(in.data(), out.data(), begin, end);
      std::vector<float> want(n, GuardedBuffer::kSentinel);
      kernels::swish_ref(x.data(), want.data(), begin, end);
      expect_close(out.to_vector(), want, kSwishTol, "swish sub-range");
    }
  }
}

TEST_CASE("swish: disjoint ranges stitched together equal one full call") {
  auto rng = make_rng(103);
  const size_t n = 128 * 96 + 5;
  const std::vector<float> x = random_floats(rng, n, -8.0f, 8.0f);
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    GuardedBuffer in(x);
    GuardedBuffer full(n);
    GuardedBuffer stitched(n);
    t->swish(in.data(), full.data(), 0, n);
    for_random_ranges(rng, n, [&](size_t b, size_t e) { t->swish(in.data(), stitched.data(), b, e); });
    expect_close(stitched.data(), full.data(), n, kExact, "stitched vs full");
  }
}

TEST_CASE("swish: in place equals out of place") {
  auto rng = make_rng(104);
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    for (size_t n : {size_t{1}, size_t{17}, size_t{100}, size_t{1027}}) {
      const std::vector<float> x = random_floats(rng, n, -20.0f, 20.0f);
      GuardedBuffer buf(x);
      GuardedBuffer out(n);
      t->swish(buf.data(), out.data(), 0, n);
      t->swish(buf.data(), buf.data(), 0, n);
      expect_close(buf.data(), out.data(), n, kExact, "in place vs out of place");
    }
  }
}

TEST_CASE("swish: dense sweep over the whole useful range") {
  // Every 2^-12 from -100 to 100 (about 819k values) plus log-spaced magnitudes down to 1e-30.
  std::vector<float> x;
  for (int i = -100 * 4096; i <= 100 * 4096; ++i) x.push_back(static_cast<float>(i) / 4096.0f);
  for (double m = 1e-30; m < 1e4; m *= 1.01) {
    x.push_back(static_cast<float>(m));
    x.push_back(static_cast<float>(-m));
  }
  const std::vector<float> want = swish_ref_of(x);
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    GuardedBuffer in(x);
    GuardedBuffer out(x.size());
    t->swish(in.data(), out.data(), 0, x.size());
    double worst = 0.0;
    for (size_t i = 0; i < x.size(); ++i) {
      if (std::fabs(want[i]) > 1e-30) worst = std::fmax(worst, std::fabs((out[i] - want[i]) / want[i]));
    }
    MESSAGE("swish " << std::string(t->name) << ": max relative error " << worst << " over " << x.size() << " inputs");
    expect_close(out.data(), want.data(), x.size(), kSwishTol, "swish sweep");
  }
}

TEST_CASE("swish: special values") {
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> x = {nan,    inf,     -inf,    0.0f,    -0.0f,    FLT_MAX, -FLT_MAX, FLT_MIN,
                                -FLT_MIN, 1e-40f, -1e-40f, 87.0f,   88.0f,    88.5f,   89.0f,    100.0f,
                                -87.0f, -87.9f,  -88.0f,  -88.1f,  -89.0f,   -100.0f, -1e10f,   1e10f,
                                -nan,   17.0f,   -17.0f,  1e-7f,   -1e-7f};
  const std::vector<float> want = swish_ref_of(x);
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    // Each value alone (scalar tail paths) and all together (full vectors).
    for (size_t i = 0; i < x.size(); ++i) {
      INFO("x " << x[i]);
      GuardedBuffer in(1);
      in[0] = x[i];
      GuardedBuffer out(1);
      t->swish(in.data(), out.data(), 0, 1);
      expect_close(out.data(), &want[i], 1, kSwishTol, "swish special");
    }
    GuardedBuffer in(x);
    GuardedBuffer out(x.size());
    t->swish(in.data(), out.data(), 0, x.size());
    expect_close(out.data(), want.data(), x.size(), kSwishTol, "swish special vector");
    CHECK(std::isnan(out[0]));
    CHECK(out[1] == inf);
    CHECK(out[2] == 0.0f);  // not NaN, not -inf
    CHECK(out[5] == FLT_MAX);
  }
}

}  // namespace
}  // namespace egp::test

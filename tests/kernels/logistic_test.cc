// sigmoid and swish: every available ISA against its _ref, one test body for both (they differ
// only in the function under test, its tolerance and its special values).
// Tolerances: |got - ref| <= 4e-7 * |ref| + floor (about 3.4 float ulps; the absolute floor
// covers the inputs below -88, where the twins return 0 and the true values are below 7e-39
// (sigmoid) and 6e-37 (swish)). That is far inside the 2e-6 absolute error a float sigmoid is
// usually held to.
#include <cfloat>
#include <cmath>
#include <limits>

#include "kernels/kernel_table.h"
#include "tests/kernels/kernel_test_util.h"

namespace egp::test {
namespace {

using kernels::KernelTable;

struct Activation {
  const char* name;
  kernels::SwishFn KernelTable::*kernel;
  kernels::SwishFn ref;
  Tolerance tol;
  float at_inf, at_zero, at_max;  // exact values at +inf, 0 and FLT_MAX

  std::vector<float> ref_of(const std::vector<float>& x) const {
    std::vector<float> y(x.size());
    ref(x.data(), y.data(), 0, x.size());
    return y;
  }
};

// SigmoidFn and SwishFn are the same function type, so one member pointer type holds both.
const Activation kActivations[] = {
    {"sigmoid", &KernelTable::sigmoid, kernels::sigmoid_ref, Tolerance{1e-37, 4e-7}, 1.0f, 0.5f, 1.0f},
    {"swish", &KernelTable::swish, kernels::swish_ref, Tolerance{1e-36, 4e-7}, INFINITY, 0.0f, FLT_MAX},
};

TEST_CASE("sigmoid and swish: every ISA matches the reference at every edge length") {
  auto rng = make_rng(101);
  for (const Activation& act : kActivations) {
  for (const KernelTable* t : available_tables()) {
    INFO(act.name << " isa " << std::string(t->name));
    for (size_t n : edge_lengths()) {
      INFO("n " << n);
      const std::vector<float> x = random_floats(rng, n, -12.0f, 12.0f);
      GuardedBuffer in(x);
      GuardedBuffer out(n);
      (t->*act.kernel)(in.data(), out.data(), 0, n);
      expect_close(out.data(), act.ref_of(x).data(), n, act.tol, act.name);
    }
  }
  }
}

TEST_CASE("sigmoid and swish: a sub-range writes only its own elements") {
  auto rng = make_rng(102);
  for (const Activation& act : kActivations) {
  for (const KernelTable* t : available_tables()) {
    INFO(act.name << " isa " << std::string(t->name));
    for (int rep = 0; rep < 50; ++rep) {
      const size_t n = static_cast<size_t>(random_int(rng, 1, 300));
      const size_t begin = static_cast<size_t>(random_int(rng, 0, static_cast<int>(n)));
      const size_t end = static_cast<size_t>(random_int(rng, static_cast<int>(begin), static_cast<int>(n)));
      INFO("n " << n << " range [" << begin << ", " << end << ")");
      const std::vector<float> x = random_floats(rng, n, -10.0f, 10.0f);
      GuardedBuffer in(x);
      GuardedBuffer out(n);
      (t->*act.kernel)(in.data(), out.data(), begin, end);
      std::vector<float> want(n, GuardedBuffer::kSentinel);
      act.ref(x.data(), want.data(), begin, end);
      expect_close(out.to_vector(), want, act.tol, act.name);
    }
  }
  }
}

TEST_CASE("sigmoid and swish: disjoint ranges stitched together equal one full call") {
  auto rng = make_rng(103);
  const size_t n = 128 * 96 + 5;
  const std::vector<float> x = random_floats(rng, n, -8.0f, 8.0f);
  for (const Activation& act : kActivations) {
  for (const KernelTable* t : available_tables()) {
    INFO(act.name << " isa " << std::string(t->name));
    GuardedBuffer in(x);
    GuardedBuffer full(n);
    GuardedBuffer stitched(n);
    (t->*act.kernel)(in.data(), full.data(), 0, n);
    for_random_ranges(rng, n, [&](size_t b, size_t e) { (t->*act.kernel)(in.data(), stitched.data(), b, e); });
    expect_close(stitched.data(), full.data(), n, kExact, "stitched vs full");
  }
  }
}

TEST_CASE("sigmoid and swish: in place equals out of place") {
  auto rng = make_rng(104);
  for (const Activation& act : kActivations) {
  for (const KernelTable* t : available_tables()) {
    INFO(act.name << " isa " << std::string(t->name));
    for (size_t n : {size_t{1}, size_t{17}, size_t{100}, size_t{1027}}) {
      const std::vector<float> x = random_floats(rng, n, -20.0f, 20.0f);
      GuardedBuffer buf(x);
      GuardedBuffer out(n);
      (t->*act.kernel)(buf.data(), out.data(), 0, n);
      (t->*act.kernel)(buf.data(), buf.data(), 0, n);
      expect_close(buf.data(), out.data(), n, kExact, "in place vs out of place");
    }
  }
  }
}

TEST_CASE("sigmoid and swish: dense sweep over the whole useful range") {
  // Every 2^-12 from -100 to 100 (about 819k values) plus log-spaced magnitudes down to 1e-30.
  std::vector<float> x;
  for (int i = -100 * 4096; i <= 100 * 4096; ++i) x.push_back(static_cast<float>(i) / 4096.0f);
  for (double m = 1e-30; m < 1e4; m *= 1.01) {
    x.push_back(static_cast<float>(m));
    x.push_back(static_cast<float>(-m));
  }
  for (const Activation& act : kActivations) {
  const std::vector<float> want = act.ref_of(x);
  for (const KernelTable* t : available_tables()) {
    INFO(act.name << " isa " << std::string(t->name));
    GuardedBuffer in(x);
    GuardedBuffer out(x.size());
    (t->*act.kernel)(in.data(), out.data(), 0, x.size());
    double worst = 0.0;
    for (size_t i = 0; i < x.size(); ++i) {
      if (std::fabs(want[i]) > 1e-30) worst = std::fmax(worst, std::fabs((out[i] - want[i]) / want[i]));
    }
    MESSAGE(act.name << " " << std::string(t->name) << ": max relative error " << worst << " over " << x.size() << " inputs");
    expect_close(out.data(), want.data(), x.size(), act.tol, act.name);
  }
  }
}

TEST_CASE("sigmoid and swish: special values") {
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> x = {nan,    inf,     -inf,    0.0f,    -0.0f,    FLT_MAX, -FLT_MAX, FLT_MIN,
                                -FLT_MIN, 1e-40f, -1e-40f, 87.0f,   88.0f,    88.5f,   89.0f,    100.0f,
                                -87.0f, -87.9f,  -88.0f,  -88.1f,  -89.0f,   -100.0f, -1e10f,   1e10f,
                                -nan,   17.0f,   -17.0f,  1e-7f,   -1e-7f};
  for (const Activation& act : kActivations) {
    const std::vector<float> want = act.ref_of(x);
    for (const KernelTable* t : available_tables()) {
      INFO(act.name << " isa " << std::string(t->name));
      // Each value alone (scalar tail paths) and all together (full vectors).
      for (size_t i = 0; i < x.size(); ++i) {
        INFO("x " << x[i]);
        GuardedBuffer in(1);
        in[0] = x[i];
        GuardedBuffer out(1);
        (t->*act.kernel)(in.data(), out.data(), 0, 1);
        expect_close(out.data(), &want[i], 1, act.tol, act.name);
      }
      GuardedBuffer in(x);
      GuardedBuffer out(x.size());
      (t->*act.kernel)(in.data(), out.data(), 0, x.size());
      expect_close(out.data(), want.data(), x.size(), act.tol, act.name);
      CHECK(std::isnan(out[0]));
      CHECK(out[1] == act.at_inf);
      CHECK(out[2] == 0.0f);  // not NaN, not -inf
      CHECK(out[3] == act.at_zero);
      CHECK(out[5] == act.at_max);
    }
  }
}

}  // namespace
}  // namespace egp::test

// add (+ fused swish): every available ISA against add_ref.
// Tolerance: exact without activation (one float add, as in the ref); with swish, the swish
// tolerance: |got - ref| <= 4e-7 * |ref| + 1e-36.
#include <limits>

#include "kernels/kernel_table.h"
#include "tests/kernels/kernel_test_util.h"

namespace egp::test {
namespace {

using kernels::Activation;
using kernels::KernelTable;

Tolerance tol_for(Activation act) { return act == Activation::kSwish ? Tolerance{1e-36, 4e-7} : kExact; }

std::vector<float> add_ref_of(const std::vector<float>& a, const std::vector<float>& b, Activation act) {
  std::vector<float> y(a.size());
  kernels::add_ref(a.data(), b.data(), y.data(), 0, a.size(), act);
  return y;
}

TEST_CASE("add: every ISA matches the reference at every edge length") {
  auto rng = make_rng(201);
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    for (Activation act : {Activation::kNone, Activation::kSwish}) {
      INFO("swish " << (act == Activation::kSwish));
      for (size_t n : edge_lengths()) {
        INFO("n " << n);
        const std::vector<float> a = random_floats(rng, n, -6.0f, 6.0f);
        const std::vector<float> b = random_floats(rng, n, -6.0f, 6.0f);
        GuardedBuffer ga(a), gb(b), out(n);
        t->add(ga.data(), gb.data(), out.data(), 0, n, act);
        expect_close(out.data(), add_ref_of(a, b, act).data(), n, tol_for(act), "add");
      }
    }
  }
}

TEST_CASE("add: in place on either operand and stitched ranges") {
  auto rng = make_rng(202);
  const size_t n = 32 * 32 * 64 + 3;
  const std::vector<float> a = random_floats(rng, n);
  const std::vector<float> b = random_floats(rng, n);
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    for (Activation act : {Activation::kNone, Activation::kSwish}) {
      GuardedBuffer ga(a), gb(b), full(n), stitched(n);
      t->add(ga.data(), gb.data(), full.data(), 0, n, act);
      expect_close(full.data(), add_ref_of(a, b, act).data(), n, tol_for(act), "add full");
      for_random_ranges(rng, n, [&](size_t s, size_t e) { t->add(ga.data(), gb.data(), stitched.data(), s, e, act); });
      expect_close(stitched.data(), full.data(), n, kExact, "stitched vs full");
      GuardedBuffer inplace_a(a), inplace_b(b);
      t->add(inplace_a.data(), gb.data(), inplace_a.data(), 0, n, act);
      expect_close(inplace_a.data(), full.data(), n, kExact, "y == a");
      t->add(ga.data(), inplace_b.data(), inplace_b.data(), 0, n, act);
      expect_close(inplace_b.data(), full.data(), n, kExact, "y == b");
    }
  }
}

TEST_CASE("add: a sub-range writes only its own elements") {
  auto rng = make_rng(203);
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    for (int rep = 0; rep < 40; ++rep) {
      const size_t n = static_cast<size_t>(random_int(rng, 1, 200));
      const size_t begin = static_cast<size_t>(random_int(rng, 0, static_cast<int>(n)));
      const size_t end = static_cast<size_t>(random_int(rng, static_cast<int>(begin), static_cast<int>(n)));
      const Activation act = rep % 2 ? Activation::kSwish : Activation::kNone;
      const std::vector<float> a = random_floats(rng, n), b = random_floats(rng, n);
      GuardedBuffer ga(a), gb(b), out(n);
      t->add(ga.data(), gb.data(), out.data(), begin, end, act);
      std::vector<float> want(n, GuardedBuffer::kSentinel);
      kernels::add_ref(a.data(), b.data(), want.data(), begin, end, act);
      expect_close(out.to_vector(), want, tol_for(act), "add sub-range");
    }
  }
}

TEST_CASE("add: special values propagate") {
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> a = {nan, 1.0f, inf, inf, -inf, -inf, 3e38f, -3e38f, -0.0f, 0.0f, -200.0f, 5.0f, -100.0f};
  const std::vector<float> b = {1.0f, nan, 1.0f, -inf, -inf, 2.0f, 3e38f, -3e38f, -0.0f, -0.0f, 100.0f, -5.0f, 12.0f};
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    for (Activation act : {Activation::kNone, Activation::kSwish}) {
      INFO("swish " << (act == Activation::kSwish));
      GuardedBuffer ga(a), gb(b), out(a.size());
      t->add(ga.data(), gb.data(), out.data(), 0, a.size(), act);
      const std::vector<float> want = add_ref_of(a, b, act);
      expect_close(out.data(), want.data(), a.size(), tol_for(act), "add special");
      CHECK(std::isnan(out[0]));
      CHECK(std::isnan(out[1]));
      CHECK(std::isnan(out[3]));  // inf + -inf
      CHECK(out[2] == inf);
      CHECK(out[6] == inf);  // overflow
      if (act == Activation::kNone) CHECK(out[4] == -inf);
      if (act == Activation::kSwish) CHECK(out[4] == 0.0f);
    }
  }
}

}  // namespace
}  // namespace egp::test

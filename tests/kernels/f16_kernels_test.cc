// The fp16 twins (IEEE half storage): each _f16_ref against the float reference twin on the
// widened inputs, and the twin an fp16 session runs (best_half_kernel_table(): the ARMv8.2 FP16
// NEON twins where the CPU has FP16 arithmetic) against the _f16_ref, on random shapes and
// ranges. Tolerances are in half ulps of the reference value (2^-10 relative at 1 ulp; an ulp
// is at least one subnormal, 2^-24):
//   swish, sigmoid, add + swish: 3 ulps + 2^-20 (the NEON twin's exp, divide and multiply run in
//   half, and it returns 0 where the true value is below ~4e-8, from x = -20 on: results that
//   small only need absolute precision, far below the network's activations);
//   add, channel scale, max-pool, upsample: exact; global average pool: 1 ulp (fp32 sum);
//   weighted sum: 3 ulps + 3 * 2^-11 * sum_i |w_i * T_i(in_i)| (the NEON twin accumulates in half FMA).
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "base/half_float.h"
#include "kernels/isa.h"
#include "tests/kernels/kernel_test_util.h"

namespace egp::test {
namespace {

using kernels::HalfKernelTable;

std::vector<uint16_t> random_halves(std::mt19937_64& rng, size_t n, float lo = -6.0f, float hi = 6.0f) {
  std::vector<uint16_t> h(n);
  for (auto& v : h) v = float_to_half_bits(random_float(rng, lo, hi));
  return h;
}

std::vector<float> widen(const std::vector<uint16_t>& h) {
  std::vector<float> f(h.size());
  for (size_t i = 0; i < h.size(); ++i) f[i] = half_bits_to_float(h[i]);
  return f;
}

// One half ulp at |v| (the spacing of halves there), at least the smallest subnormal.
double half_ulp(double v) {
  const double a = std::fabs(v);
  if (a < std::ldexp(1.0, -14)) return std::ldexp(1.0, -24);
  return std::ldexp(1.0, static_cast<int>(std::floor(std::log2(a))) - 10);
}

// got (halves) against want (floats or widened halves): within ulps half ulps + extra[i].
size_t expect_halves(const std::vector<uint16_t>& got, const std::vector<float>& want, double ulps, const char* what,
                     const std::vector<double>& extra = {}) {
  REQUIRE(got.size() == want.size());
  size_t bad = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    const double g = half_bits_to_float(got[i]), w = want[i];
    bool ok;
    double allowed = 0;
    if (std::isnan(w) || std::isnan(g)) {
      ok = std::isnan(w) && std::isnan(g);
    } else if (std::isinf(w) || std::isinf(g)) {
      ok = g == w;
    } else {
      allowed = ulps * half_ulp(w) + (extra.empty() ? 0.0 : extra[i]);
      ok = std::fabs(g - w) <= allowed;
    }
    if (!ok && ++bad <= 5)
      FAIL_CHECK(what << ": element " << i << " of " << got.size() << ": got " << g << " want " << w << " (allowed "
                      << allowed << ")");
  }
  return bad;
}

// The absolute slack of the half activations (see the top).
std::vector<double> activation_floor(size_t n) { return std::vector<double>(n, std::ldexp(1.0, -20)); }

// The twins under test against the ref: the ref itself only where it is also the best table.
std::vector<const HalfKernelTable*> optimized_half_tables() {
  const HalfKernelTable& best = kernels::best_half_kernel_table();
  if (&best == &kernels::half_reference_kernel_table()) return {};
  return {&best};
}

TEST_CASE("f16: the table in use is the NEON FP16 one exactly where the CPU has FP16 arithmetic") {
  const HalfKernelTable& best = kernels::best_half_kernel_table();
  CHECK(std::string(best.name) == (kernels::fp16_arithmetic_available() ? "neon_f16" : "ref"));
  // Under qemu the emulated CPU is named in QEMU_CPU: the A53 (ARMv8.0) has none, the A76 has it.
  const char* cpu = std::getenv("QEMU_CPU");
  if (cpu && std::string(cpu) == "cortex-a53") CHECK_FALSE(kernels::fp16_arithmetic_available());
  if (cpu && std::string(cpu) == "cortex-a76") CHECK(kernels::fp16_arithmetic_available());
#if defined(__x86_64__) || defined(_M_X64)
  CHECK_FALSE(kernels::fp16_arithmetic_available());
#endif
  for (const HalfKernelTable* t : {&best, &kernels::half_reference_kernel_table()}) {
    CHECK((t->swish && t->sigmoid && t->add && t->channel_scale && t->global_average_pool && t->maxpool2d_zero &&
           t->upsample2x_nearest && t->weighted_sum && t->strided_copy));
  }
}

TEST_CASE("f16: swish, sigmoid and add at every edge length, over stitched ranges") {
  auto rng = make_rng(0xF16A);
  const HalfKernelTable& ref = kernels::half_reference_kernel_table();
  const kernels::KernelTable& fref = kernels::reference_kernel_table();
  for (size_t n : edge_lengths()) {
    const std::vector<uint16_t> a = random_halves(rng, n, -12.0f, 12.0f), b = random_halves(rng, n);
    const std::vector<float> fa = widen(a), fb = widen(b);
    std::vector<uint16_t> want_swish(n), want_sigmoid(n), want_add(n), want_add_swish(n);
    ref.swish(a.data(), want_swish.data(), 0, n);
    ref.sigmoid(a.data(), want_sigmoid.data(), 0, n);
    ref.add(a.data(), b.data(), want_add.data(), 0, n, kernels::Activation::kNone);
    ref.add(a.data(), b.data(), want_add_swish.data(), 0, n, kernels::Activation::kSwish);
    // The refs against the float refs on the widened halves.
    std::vector<float> f(n);
    fref.swish(fa.data(), f.data(), 0, n);
    expect_halves(want_swish, f, 0.5, "swish_ref_f16 vs swish_ref");
    fref.sigmoid(fa.data(), f.data(), 0, n);
    expect_halves(want_sigmoid, f, 0.5, "sigmoid_ref_f16 vs sigmoid_ref");
    fref.add(fa.data(), fb.data(), f.data(), 0, n, kernels::Activation::kNone);
    expect_halves(want_add, f, 0.5, "add_ref_f16 vs add_ref");
    for (const HalfKernelTable* t : optimized_half_tables()) {
      INFO(t->name << " n=" << n);
      std::vector<uint16_t> got(n, 0x7e00);
      for_random_ranges(rng, n, [&](size_t lo, size_t hi) { t->swish(a.data(), got.data(), lo, hi); });
      expect_halves(got, widen(want_swish), 3, "swish", activation_floor(n));
      std::vector<uint16_t> in_place = a;
      t->sigmoid(in_place.data(), in_place.data(), 0, n);
      expect_halves(in_place, widen(want_sigmoid), 3, "sigmoid in place", activation_floor(n));
      for_random_ranges(rng, n, [&](size_t lo, size_t hi) { t->add(a.data(), b.data(), got.data(), lo, hi, kernels::Activation::kNone); });
      expect_halves(got, widen(want_add), 0, "add");
      for_random_ranges(rng, n, [&](size_t lo, size_t hi) { t->add(a.data(), b.data(), got.data(), lo, hi, kernels::Activation::kSwish); });
      expect_halves(got, widen(want_add_swish), 3, "add + swish", activation_floor(n));
    }
  }
}

TEST_CASE("f16: swish and sigmoid of infinities, NaN, zeros and the extremes of the half range") {
  const std::vector<uint16_t> x = {0x7c00, 0xfc00, 0x7e00, 0x0000, 0x8000, 0x7bff, 0xfbff, 0x0001, 0x8001,
                                   float_to_half_bits(-24.5f), float_to_half_bits(-16.0f), float_to_half_bits(9.75f)};
  const HalfKernelTable& ref = kernels::half_reference_kernel_table();
  std::vector<uint16_t> want_swish(x.size()), want_sigmoid(x.size());
  ref.swish(x.data(), want_swish.data(), 0, x.size());
  ref.sigmoid(x.data(), want_sigmoid.data(), 0, x.size());
  CHECK(half_bits_to_float(want_swish[0]) == INFINITY);
  CHECK(half_bits_to_float(want_swish[1]) == 0.0f);
  CHECK(std::isnan(half_bits_to_float(want_swish[2])));
  CHECK(half_bits_to_float(want_sigmoid[0]) == 1.0f);
  CHECK(half_bits_to_float(want_sigmoid[1]) == 0.0f);
  for (const HalfKernelTable* t : optimized_half_tables()) {
    INFO(t->name);
    std::vector<uint16_t> got(x.size());
    t->swish(x.data(), got.data(), 0, x.size());
    expect_halves(got, widen(want_swish), 3, "swish special values", activation_floor(x.size()));
    t->sigmoid(x.data(), got.data(), 0, x.size());
    expect_halves(got, widen(want_sigmoid), 3, "sigmoid special values", activation_floor(x.size()));
  }
}

// All 65536 halves (every exponent, both clamps of the exp, subnormals, infinities, NaNs) under
// the same bound as the random ranges above.
TEST_CASE("f16: swish and sigmoid of every half") {
  std::vector<uint16_t> x(65536);
  for (size_t i = 0; i < x.size(); ++i) x[i] = static_cast<uint16_t>(i);
  const HalfKernelTable& ref = kernels::half_reference_kernel_table();
  std::vector<uint16_t> want_swish(x.size()), want_sigmoid(x.size());
  ref.swish(x.data(), want_swish.data(), 0, x.size());
  ref.sigmoid(x.data(), want_sigmoid.data(), 0, x.size());
  for (const HalfKernelTable* t : optimized_half_tables()) {
    INFO(t->name);
    std::vector<uint16_t> got(x.size());
    t->swish(x.data(), got.data(), 0, x.size());
    CHECK(expect_halves(got, widen(want_swish), 3, "swish of every half", activation_floor(x.size())) == 0);
    t->sigmoid(x.data(), got.data(), 0, x.size());
    CHECK(expect_halves(got, widen(want_sigmoid), 3, "sigmoid of every half", activation_floor(x.size())) == 0);
  }
}

TEST_CASE("f16: channel scale and global average pool for every edge channel count") {
  auto rng = make_rng(0xF16B);
  const HalfKernelTable& ref = kernels::half_reference_kernel_table();
  const kernels::KernelTable& fref = kernels::reference_kernel_table();
  for (int c : edge_channels()) {
    const size_t pixels = static_cast<size_t>(random_int(rng, 1, 70));
    const size_t n = pixels * static_cast<size_t>(c);
    const std::vector<uint16_t> x = random_halves(rng, n), s = random_halves(rng, static_cast<size_t>(c), 0.0f, 1.0f);
    std::vector<uint16_t> want(n), want_mean(static_cast<size_t>(c));
    ref.channel_scale(x.data(), s.data(), want.data(), c, 0, pixels);
    ref.global_average_pool(x.data(), pixels, c, want_mean.data(), 0, c);
    std::vector<float> f(n), fmean(static_cast<size_t>(c));
    fref.channel_scale(widen(x).data(), widen(s).data(), f.data(), c, 0, pixels);
    expect_halves(want, f, 0.5, "channel_scale_ref_f16 vs channel_scale_ref");
    fref.global_average_pool(widen(x).data(), pixels, c, fmean.data(), 0, c);
    expect_halves(want_mean, fmean, 0.5, "global_average_pool_ref_f16 vs global_average_pool_ref");
    for (const HalfKernelTable* t : optimized_half_tables()) {
      INFO(t->name << " channels " << c << " pixels " << pixels);
      std::vector<uint16_t> got(n, 0x7e00), mean(static_cast<size_t>(c), 0x7e00);
      for_random_ranges(rng, pixels, [&](size_t lo, size_t hi) { t->channel_scale(x.data(), s.data(), got.data(), c, lo, hi); });
      expect_halves(got, widen(want), 0, "channel_scale");
      for_random_ranges(rng, static_cast<size_t>(c), [&](size_t lo, size_t hi) {
        t->global_average_pool(x.data(), pixels, c, mean.data(), static_cast<int>(lo), static_cast<int>(hi));
      });
      // The fp32 sum of up to 70 halves in [-6, 6] may cancel: a floor of 1e-6 on top of 1 ulp.
      expect_halves(mean, widen(want_mean), 1, "global_average_pool", std::vector<double>(static_cast<size_t>(c), 1e-6));
    }
  }
}

TEST_CASE("f16: zero-padded max-pool and nearest upsample on random shapes and row ranges") {
  auto rng = make_rng(0xF16C);
  const HalfKernelTable& ref = kernels::half_reference_kernel_table();
  const kernels::KernelTable& fref = kernels::reference_kernel_table();
  for (int round = 0; round < 60; ++round) {
    const int h = random_int(rng, 1, 13), w = random_int(rng, 1, 13), c = edge_channels()[static_cast<size_t>(random_int(rng, 0, 19))];
    const int k = random_int(rng, 1, 3) * 2 - 1, s = random_int(rng, 1, 2);
    const kernels::MaxPoolParams mp = round % 2 ? kernels::maxpool_params_same(h, w, c, k, k, s, s)
                                                : kernels::maxpool_params_explicit(h, w, c, k, k, s, s, k / 2, k / 2, k / 2, k / 2);
    const std::vector<uint16_t> x = random_halves(rng, static_cast<size_t>(h) * static_cast<size_t>(w) * static_cast<size_t>(c), -5.0f, 1.0f);
    const size_t out_n = static_cast<size_t>(mp.out_h) * static_cast<size_t>(mp.out_w) * static_cast<size_t>(c);
    std::vector<uint16_t> want(out_n);
    ref.maxpool2d_zero(mp, x.data(), want.data(), 0, mp.out_h);
    std::vector<float> f(out_n);
    fref.maxpool2d_zero(mp, widen(x).data(), f.data(), 0, mp.out_h);
    expect_halves(want, f, 0, "maxpool2d_zero_ref_f16 vs maxpool2d_zero_ref");
    const kernels::Upsample2xParams up{h, w, c, 2 * h, 2 * w};
    const size_t up_n = 4 * x.size();
    std::vector<uint16_t> want_up(up_n);
    ref.upsample2x_nearest(up, x.data(), want_up.data(), 0, up.out_h);
    std::vector<float> fup(up_n);
    fref.upsample2x_nearest(up, widen(x).data(), fup.data(), 0, up.out_h);
    expect_halves(want_up, fup, 0, "upsample2x_nearest_ref_f16 vs upsample2x_nearest_ref");
    for (const HalfKernelTable* t : optimized_half_tables()) {
      INFO(t->name << " " << h << "x" << w << "x" << c << " k" << k << " s" << s);
      std::vector<uint16_t> got(out_n, 0x7e00), got_up(up_n, 0x7e00);
      for_random_ranges(rng, static_cast<size_t>(mp.out_h), [&](size_t lo, size_t hi) {
        t->maxpool2d_zero(mp, x.data(), got.data(), static_cast<int>(lo), static_cast<int>(hi));
      });
      expect_halves(got, widen(want), 0, "maxpool2d_zero");
      for_random_ranges(rng, static_cast<size_t>(up.out_h), [&](size_t lo, size_t hi) {
        t->upsample2x_nearest(up, x.data(), got_up.data(), static_cast<int>(lo), static_cast<int>(hi));
      });
      expect_halves(got_up, widen(want_up), 0, "upsample2x_nearest");
    }
  }
}

TEST_CASE("f16: the BiFPN weighted sum with every transform, 1 to 3 inputs") {
  auto rng = make_rng(0xF16D);
  const HalfKernelTable& ref = kernels::half_reference_kernel_table();
  const kernels::KernelTable& fref = kernels::reference_kernel_table();
  for (int round = 0; round < 40; ++round) {
    const int oh = random_int(rng, 1, 9), ow = random_int(rng, 1, 9), c = edge_channels()[static_cast<size_t>(random_int(rng, 0, 19))];
    kernels::WeightedSumF16Params p{};
    kernels::WeightedSumParams fp{};
    kernels::WeightedSumF16Params bound_p{};
    p.out_h = fp.out_h = bound_p.out_h = oh;
    p.out_w = fp.out_w = bound_p.out_w = ow;
    p.channels = fp.channels = bound_p.channels = c;
    p.count = fp.count = bound_p.count = random_int(rng, 1, 3);
    p.activation = fp.activation = round % 2 ? kernels::Activation::kSwish : kernels::Activation::kNone;
    bound_p.activation = kernels::Activation::kNone;
    std::vector<std::vector<uint16_t>> data(3), abs_data(3);
    std::vector<std::vector<float>> fdata(3);
    for (int i = 0; i < p.count; ++i) {
      const auto tr = static_cast<kernels::FuseTransform>(random_int(rng, 0, 2));
      int h = oh, w = ow;
      if (tr == kernels::FuseTransform::kUpsample2x) h = (oh + 1) / 2, w = (ow + 1) / 2;
      if (tr == kernels::FuseTransform::kMaxPool3x3s2) h = 2 * oh - random_int(rng, 0, 1), w = 2 * ow - random_int(rng, 0, 1);
      data[static_cast<size_t>(i)] = random_halves(rng, static_cast<size_t>(h) * static_cast<size_t>(w) * static_cast<size_t>(c), -3.0f, 3.0f);
      fdata[static_cast<size_t>(i)] = widen(data[static_cast<size_t>(i)]);
      abs_data[static_cast<size_t>(i)] = data[static_cast<size_t>(i)];
      for (auto& v : abs_data[static_cast<size_t>(i)]) v &= 0x7fff;
      const float weight = random_float(rng, 0.0f, 1.0f);
      p.inputs[i] = {data[static_cast<size_t>(i)].data(), h, w, tr, weight};
      fp.inputs[i] = {fdata[static_cast<size_t>(i)].data(), h, w, tr, weight};
      bound_p.inputs[i] = {abs_data[static_cast<size_t>(i)].data(), h, w, tr, weight};
    }
    const size_t n = static_cast<size_t>(oh) * static_cast<size_t>(ow) * static_cast<size_t>(c);
    std::vector<uint16_t> want(n), sum_abs(n);
    ref.weighted_sum(p, want.data(), 0, oh);
    std::vector<float> f(n);
    fref.weighted_sum(fp, f.data(), 0, oh);
    expect_halves(want, f, 0.5, "weighted_sum_ref_f16 vs weighted_sum_ref");
    // sum_i |w_i| * T_i(|x_i|) >= sum_i |w_i * T_i(x_i)|: the scale of the half FMA rounding.
    ref.weighted_sum(bound_p, sum_abs.data(), 0, oh);
    std::vector<double> extra(n);
    for (size_t i = 0; i < n; ++i)
      extra[i] = 1.1 * 3 * std::ldexp(1.0, -11) * half_bits_to_float(sum_abs[i]) + activation_floor(1)[0];
    for (const HalfKernelTable* t : optimized_half_tables()) {
      INFO(t->name << " out " << oh << "x" << ow << "x" << c << " inputs " << p.count);
      std::vector<uint16_t> got(n, 0x7e00);
      for_random_ranges(rng, static_cast<size_t>(oh), [&](size_t lo, size_t hi) {
        t->weighted_sum(p, got.data(), static_cast<int>(lo), static_cast<int>(hi));
      });
      expect_halves(got, widen(want), 3, "weighted_sum", extra);
    }
  }
}

}  // namespace
}  // namespace egp::test

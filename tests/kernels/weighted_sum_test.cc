// weighted_sum (the fused BiFPN node): every available ISA against weighted_sum_ref, and the ref
// against an independent composition of the standalone ref kernels.
// Tolerance (inputs in [-3, 3], weights normalized to sum ~1 as the converter folds them):
// |got - ref| <= 4e-7 + 5e-7 * |ref|. The float sum of up to three products cancels to small values
// with an absolute error of about an ulp of the terms (observed <= 1.7e-7); swish adds its own
// <= 1.8e-7 relative.
#include <algorithm>
#include <limits>
#include <memory>
#include <string>

#include "kernels/kernel_table.h"
#include "tests/kernels/kernel_test_util.h"

namespace egp::test {
namespace {

using kernels::Activation;
using kernels::FuseTransform;
using kernels::KernelTable;
using kernels::WeightedSumParams;

constexpr Tolerance kFuseTol{4e-7, 5e-7};

struct Input {
  FuseTransform transform;
  int h, w;
  std::vector<float> data;
  float weight;
};

struct FuseCase {
  int out_h, out_w, channels;
  std::vector<Input> inputs;
  Activation act;

  size_t out_size() const {
    return static_cast<size_t>(out_h) * static_cast<size_t>(out_w) * static_cast<size_t>(channels);
  }
  // Params reading from `data[i]` (the case's own vectors, or guarded copies of them).
  WeightedSumParams params(const std::vector<const float*>& data) const {
    WeightedSumParams p{};
    p.out_h = out_h;
    p.out_w = out_w;
    p.channels = channels;
    p.count = static_cast<int>(inputs.size());
    for (size_t i = 0; i < inputs.size(); ++i) {
      p.inputs[i] = {data[i], inputs[i].h, inputs[i].w, inputs[i].transform, inputs[i].weight};
    }
    p.activation = act;
    return p;
  }
  WeightedSumParams params() const {
    std::vector<const float*> data;
    for (const Input& in : inputs) data.push_back(in.data.data());
    return params(data);
  }
};

const char* transform_name(FuseTransform t) {
  switch (t) {
    case FuseTransform::kIdentity:
      return "identity";
    case FuseTransform::kUpsample2x:
      return "upsample2x";
    case FuseTransform::kMaxPool3x3s2:
      return "maxpool3x3s2";
  }
  return "?";
}

// The input size each transform needs for an out_h x out_w output; `odd` picks 2*out - 1 over
// 2*out for the pool (both pool to `out`; the padding is (1, 1) vs (0, 1)).
Input make_input(std::mt19937_64& rng, FuseTransform t, int out_h, int out_w, int c, bool odd) {
  Input in{t, out_h, out_w, {}, 0.0f};
  if (t == FuseTransform::kUpsample2x) {
    in.h = (out_h + 1) / 2;
    in.w = (out_w + 1) / 2;
  } else if (t == FuseTransform::kMaxPool3x3s2) {
    in.h = odd ? 2 * out_h - 1 : 2 * out_h;
    in.w = odd ? 2 * out_w - 1 : 2 * out_w;
  }
  in.data = random_floats(rng, static_cast<size_t>(in.h) * static_cast<size_t>(in.w) * static_cast<size_t>(c));
  return in;
}

void normalize_weights(std::mt19937_64& rng, FuseCase& fc) {
  std::vector<float> w;
  float sum = 0.0f;
  for (size_t i = 0; i < fc.inputs.size(); ++i) {
    w.push_back(random_floats(rng, 1, 0.0f, 1.0f)[0]);
    sum += w.back();
  }
  for (size_t i = 0; i < fc.inputs.size(); ++i) fc.inputs[i].weight = w[i] / (sum + 1e-4f);
}

std::vector<float> run_ref(const FuseCase& fc) {
  std::vector<float> y(fc.out_size());
  kernels::weighted_sum_ref(fc.params(), y.data(), 0, fc.out_h);
  return y;
}

std::string describe(const FuseCase& fc) {
  std::string s = "out " + std::to_string(fc.out_h) + "x" + std::to_string(fc.out_w) + "x" + std::to_string(fc.channels) +
                  (fc.act == Activation::kSwish ? " swish" : " none");
  for (const Input& in : fc.inputs) {
    s += std::string(" | ") + transform_name(in.transform) + " " + std::to_string(in.h) + "x" + std::to_string(in.w) +
         " w=" + std::to_string(in.weight);
  }
  return s;
}

// Runs every ISA on guarded copies of the inputs (rows [0, out_h) or stitched random ranges) and
// compares with `want`.
void check_all_isas(const FuseCase& fc, const std::vector<float>& want, Tolerance tol, std::mt19937_64* stitch_rng) {
  INFO(describe(fc));
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    std::vector<std::unique_ptr<GuardedBuffer>> guarded;
    std::vector<const float*> data;
    for (const Input& in : fc.inputs) {
      guarded.push_back(std::make_unique<GuardedBuffer>(in.data));
      data.push_back(guarded.back()->data());
    }
    const WeightedSumParams p = fc.params(data);
    GuardedBuffer out(fc.out_size());
    if (stitch_rng != nullptr) {
      for_random_ranges(*stitch_rng, static_cast<size_t>(fc.out_h), [&](size_t b, size_t e) {
        t->weighted_sum(p, out.data(), static_cast<int>(b), static_cast<int>(e));
      });
    } else {
      t->weighted_sum(p, out.data(), 0, fc.out_h);
    }
    expect_close(out.data(), want.data(), want.size(), tol, "weighted_sum");
  }
}

TEST_CASE("weighted_sum: random shapes transforms and input counts on every ISA") {
  auto rng = make_rng(701);
  const int sizes[] = {1, 2, 3, 4, 5, 7, 8, 9, 16, 17};
  const FuseTransform kinds[] = {FuseTransform::kIdentity, FuseTransform::kUpsample2x, FuseTransform::kMaxPool3x3s2};
  for (int rep = 0; rep < 300; ++rep) {
    FuseCase fc{};
    fc.out_h = sizes[random_int(rng, 0, 9)];
    fc.out_w = rep % 3 == 0 ? sizes[random_int(rng, 0, 9)] : fc.out_h;
    fc.channels = edge_channels()[static_cast<size_t>(random_int(rng, 0, static_cast<int>(edge_channels().size()) - 1))];
    fc.act = rep % 4 == 0 ? Activation::kNone : Activation::kSwish;
    const int count = random_int(rng, 1, 3);
    for (int i = 0; i < count; ++i) {
      fc.inputs.push_back(make_input(rng, kinds[random_int(rng, 0, 2)], fc.out_h, fc.out_w, fc.channels,
                                     random_int(rng, 0, 1) == 1));
    }
    normalize_weights(rng, fc);
    check_all_isas(fc, run_ref(fc), kFuseTol, nullptr);
  }
}

TEST_CASE("weighted_sum: the exact BiFPN nodes at 64 channels on levels 32 16 8 4 2") {
  auto rng = make_rng(702);
  const FuseTransform I = FuseTransform::kIdentity, U = FuseTransform::kUpsample2x, P = FuseTransform::kMaxPool3x3s2;
  // Top-down: swish(w0 P_in + w1 up(P_td above)); bottom-up: swish(w0 P_in + w1 P_td + w2 pool(P_out
  // below)); the top level out: swish(w0 P7_in + w1 pool(P6_out)).
  const std::vector<std::vector<FuseTransform>> nodes = {{I, U}, {I, I, P}, {I, P}};
  for (int s : {32, 16, 8, 4, 2}) {
    for (const auto& node : nodes) {
      FuseCase fc{s, s, 64, {}, Activation::kSwish};
      for (FuseTransform t : node) fc.inputs.push_back(make_input(rng, t, s, s, 64, false));
      normalize_weights(rng, fc);
      check_all_isas(fc, run_ref(fc), kFuseTol, &rng);
    }
  }
}

TEST_CASE("weighted_sum: MAXPOOL3X3S2 equals maxpool2d_zero then an identity weighted sum") {
  auto rng = make_rng(703);
  for (int rep = 0; rep < 60; ++rep) {
    const int in_h = random_int(rng, 1, 20);
    const int in_w = random_int(rng, 1, 20);
    const int c = edge_channels()[static_cast<size_t>(random_int(rng, 0, static_cast<int>(edge_channels().size()) - 1))];
    const kernels::MaxPoolParams mp = kernels::maxpool_params_same(in_h, in_w, c, 3, 3, 2, 2);
    FuseCase fused{mp.out_h, mp.out_w, c, {}, rep % 2 ? Activation::kSwish : Activation::kNone};
    fused.inputs.push_back(make_input(rng, FuseTransform::kIdentity, mp.out_h, mp.out_w, c, false));
    Input pooled_in{FuseTransform::kMaxPool3x3s2, in_h, in_w,
                    random_floats(rng, static_cast<size_t>(in_h) * static_cast<size_t>(in_w) * static_cast<size_t>(c),
                                  -3.0f, 1.0f),
                    0.0f};
    fused.inputs.push_back(pooled_in);
    normalize_weights(rng, fused);
    // The composition: pool with the standalone reference, then sum two identity inputs.
    FuseCase composed = fused;
    composed.inputs[1].transform = FuseTransform::kIdentity;
    composed.inputs[1].h = mp.out_h;
    composed.inputs[1].w = mp.out_w;
    composed.inputs[1].data.assign(fused.out_size(), 0.0f);
    kernels::maxpool2d_zero_ref(mp, pooled_in.data.data(), composed.inputs[1].data.data(), 0, mp.out_h);
    const std::vector<float> want = run_ref(composed);
    INFO(describe(fused));
    expect_close(run_ref(fused), want, kExact, "ref fused vs ref composition");
    check_all_isas(fused, want, kFuseTol, nullptr);
  }
}

TEST_CASE("weighted_sum: UPSAMPLE2X equals upsample2x_nearest then an identity weighted sum") {
  auto rng = make_rng(704);
  for (int rep = 0; rep < 40; ++rep) {
    const int oh = random_int(rng, 1, 18);
    const int ow = random_int(rng, 1, 18);
    const int c = edge_channels()[static_cast<size_t>(random_int(rng, 0, static_cast<int>(edge_channels().size()) - 1))];
    FuseCase fused{oh, ow, c, {}, Activation::kSwish};
    fused.inputs.push_back(make_input(rng, FuseTransform::kUpsample2x, oh, ow, c, false));
    fused.inputs.push_back(make_input(rng, FuseTransform::kIdentity, oh, ow, c, false));
    normalize_weights(rng, fused);
    FuseCase composed = fused;
    kernels::Upsample2xParams up{fused.inputs[0].h, fused.inputs[0].w, c, oh, ow};
    composed.inputs[0] = {FuseTransform::kIdentity, oh, ow, std::vector<float>(fused.out_size()), fused.inputs[0].weight};
    kernels::upsample2x_nearest_ref(up, fused.inputs[0].data.data(), composed.inputs[0].data.data(), 0, oh);
    const std::vector<float> want = run_ref(composed);
    INFO(describe(fused));
    expect_close(run_ref(fused), want, kExact, "ref fused vs ref composition");
    check_all_isas(fused, want, kFuseTol, nullptr);
  }
}

TEST_CASE("weighted_sum: all-negative pool input gives 0 where the window is padded") {
  // One pooled input, weight 1, no activation: exactly maxpool 3x3 s2 with zero SAME padding.
  std::vector<float> x(16);
  for (int i = 0; i < 16; ++i) x[static_cast<size_t>(i)] = -1.0f - static_cast<float>(i);
  FuseCase fc{2, 2, 1, {{FuseTransform::kMaxPool3x3s2, 4, 4, x, 1.0f}}, Activation::kNone};
  const std::vector<float> expected = {-1.0f, 0.0f, 0.0f, 0.0f};
  expect_close(run_ref(fc), expected, kExact, "ref");
  check_all_isas(fc, expected, kExact, nullptr);
}

TEST_CASE("weighted_sum: row ranges write only their rows") {
  auto rng = make_rng(705);
  FuseCase fc{16, 16, 67, {}, Activation::kSwish};
  fc.inputs.push_back(make_input(rng, FuseTransform::kIdentity, 16, 16, 67, false));
  fc.inputs.push_back(make_input(rng, FuseTransform::kUpsample2x, 16, 16, 67, false));
  fc.inputs.push_back(make_input(rng, FuseTransform::kMaxPool3x3s2, 16, 16, 67, true));
  normalize_weights(rng, fc);
  const std::vector<float> full = run_ref(fc);
  const size_t row = 16 * 67;
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    GuardedBuffer a(fc.inputs[0].data), b(fc.inputs[1].data), c(fc.inputs[2].data), out(fc.out_size());
    t->weighted_sum(fc.params({a.data(), b.data(), c.data()}), out.data(), 5, 9);
    std::vector<float> want(fc.out_size(), GuardedBuffer::kSentinel);
    std::copy(full.begin() + 5 * row, full.begin() + 9 * row, want.begin() + 5 * row);
    expect_close(out.to_vector(), want, kFuseTol, "rows [5, 9)");
  }
}

TEST_CASE("weighted_sum: NaN and infinities propagate through every transform") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  auto rng = make_rng(706);
  for (int c : {1, 5, 16, 17, 64, 67}) {
    for (Activation act : {Activation::kNone, Activation::kSwish}) {
      FuseCase fc{6, 5, c, {}, act};
      fc.inputs.push_back(make_input(rng, FuseTransform::kIdentity, 6, 5, c, false));
      fc.inputs.push_back(make_input(rng, FuseTransform::kUpsample2x, 6, 5, c, false));
      fc.inputs.push_back(make_input(rng, FuseTransform::kMaxPool3x3s2, 6, 5, c, true));
      normalize_weights(rng, fc);
      const size_t cc = static_cast<size_t>(c);
      fc.inputs[0].data[0] = nan;                        // out (0, 0), channel 0
      fc.inputs[0].data[(1 * 5 + 1) * cc + cc - 1] = inf;  // out (1, 1), last channel
      fc.inputs[1].data[(2 * 3 + 2) * cc + cc / 2] = -inf; // out rows 4-5, cols 4, middle channel
      fc.inputs[2].data[(5 * 9 + 4) * cc + 0] = nan;     // pooled into out (2, 2) and neighbours
      fc.inputs[2].data[(10 * 9 + 8) * cc + cc - 1] = inf;
      const std::vector<float> want = run_ref(fc);
      CHECK(std::isnan(want[0]));
      check_all_isas(fc, want, kFuseTol, nullptr);
    }
  }
}

}  // namespace
}  // namespace egp::test

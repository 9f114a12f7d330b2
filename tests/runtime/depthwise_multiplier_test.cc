// DepthwiseConv2D with a channel multiplier (the converter's merged translation-head depthwise):
// output channel k*C + c is the k-th output of input channel c, run as one XNNPACK depthwise
// operator per multiple. Checked against the grouped dense conv it stands for (C groups, m outputs
// each), computed by the test reference executor's plain Conv2D loops, at 1 and 2 threads, with
// fp32 and fp16 weights, and in fp16 arithmetic where the CPU has it. The loader rejects bad
// multipliers and sizes, naming them.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "base/half_float.h"
#include "runtime/format/file_header.h"
#include "runtime/precision.h"
#include "runtime/session.h"
#include "tests/support/egp_builder.h"
#include "tests/support/egp_reference_executor.h"
#include "tests/support/session_run.h"
#include "tests/support/test_random.h"

namespace egp {
namespace {

struct Shape {
  int h, w, c, multiplier, kernel, stride;
  fb::Activation activation;
};

// One convolution: TF-SAME pads, weights [k, k, m*C] and bias [m*C] in blocked order, all
// values exactly representable as halves (so fp16 and fp32 files hold the same numbers).
struct Conv {
  Shape s;
  int oh, ow, pad_top, pad_left, pad_bottom, pad_right;
  std::vector<float> weights, bias;
  int out_channels() const { return s.c * s.multiplier; }
};

std::vector<float> half_exact(std::vector<float> v) {
  for (float& x : v) x = half_bits_to_float(float_to_half_bits(x));
  return v;
}

Conv make_conv(const Shape& s, std::mt19937_64& rng) {
  Conv cv{s, 0, 0, 0, 0, 0, 0, {}, {}};
  auto same = [&](int in, int* out, int* before, int* after) {
    *out = (in + s.stride - 1) / s.stride;
    const int total = std::max((*out - 1) * s.stride + s.kernel - in, 0);
    *before = total / 2;
    *after = total - total / 2;
  };
  same(s.h, &cv.oh, &cv.pad_top, &cv.pad_bottom);
  same(s.w, &cv.ow, &cv.pad_left, &cv.pad_right);
  cv.weights = half_exact(test::random_floats(rng, static_cast<size_t>(s.kernel * s.kernel * cv.out_channels()), -1.0f, 1.0f));
  cv.bias = half_exact(test::random_floats(rng, static_cast<size_t>(cv.out_channels()), -1.0f, 1.0f));
  return cv;
}

std::vector<uint16_t> halves_of(const std::vector<float>& v) {
  std::vector<uint16_t> h;
  for (float x : v) h.push_back(float_to_half_bits(x));
  return h;
}

struct FileOptions {
  bool half_weights = false;
  std::optional<int> multiplier;   // the field written (none: the conv's)
  int out_channels = 0;            // the output tensor's channels (0: the conv's)
  size_t weight_elements = 0;      // the weights buffer's length (0: the conv's)
  size_t bias_elements = 0;        // the bias buffer's length (0: the conv's)
  uint32_t schema_version = 0;     // 0: the newest
};

// input [1,H,W,C] -> DepthwiseConv2D (multiplier m) -> output [1,OH,OW,m*C]
std::vector<uint8_t> depthwise_file(const Conv& cv, const FileOptions& o = {}) {
  test::EgpBuilder b;
  const int in = b.add_tensor("input", {1, cv.s.h, cv.s.w, cv.s.c}, {1, cv.s.c, cv.s.h, cv.s.w});
  const int out_c = o.out_channels ? o.out_channels : cv.out_channels();
  const int out = b.add_tensor("output", {1, cv.oh, cv.ow, out_c}, {1, out_c, cv.oh, cv.ow});
  std::vector<float> w = cv.weights, bias = cv.bias;
  if (o.weight_elements) w.resize(o.weight_elements, 0.5f);
  if (o.bias_elements) bias.resize(o.bias_elements, 0.5f);
  const int wb = o.half_weights ? b.add_half_buffer(halves_of(w)) : b.add_buffer(w);
  const int bb = o.half_weights ? b.add_half_buffer(halves_of(bias)) : b.add_buffer(bias);
  b.add_op(fb::OpParams::DepthwiseConv2D,
           fb::CreateDepthwiseConv2D(b.fbb(), cv.s.kernel, cv.s.kernel, cv.s.stride, cv.s.stride, cv.pad_top, cv.pad_left,
                                     cv.pad_bottom, cv.pad_right, wb, bb, cv.s.activation,
                                     o.multiplier.value_or(cv.s.multiplier))
               .Union(),
           {in}, {out}, "dw");
  return b.finish({in}, {out}, o.schema_version);
}

// The same convolution as a dense Conv2D with groups = C and m outputs per group: output
// c*m + k = multiple k of channel c; weights OHWI [C*m, k, k, 1].
std::vector<uint8_t> grouped_file(const Conv& cv) {
  const int m = cv.s.multiplier, c = cv.s.c, taps = cv.s.kernel * cv.s.kernel, oc = cv.out_channels();
  std::vector<float> w(cv.weights.size()), bias(cv.bias.size());
  for (int k = 0; k < m; ++k) {
    for (int ch = 0; ch < c; ++ch) {
      for (int t = 0; t < taps; ++t) w[(ch * m + k) * taps + t] = cv.weights[t * oc + k * c + ch];
      bias[ch * m + k] = cv.bias[k * c + ch];
    }
  }
  test::EgpBuilder b;
  const int in = b.add_tensor("input", {1, cv.s.h, cv.s.w, c}, {1, c, cv.s.h, cv.s.w});
  const int out = b.add_tensor("output", {1, cv.oh, cv.ow, oc}, {1, oc, cv.oh, cv.ow});
  const int wb = b.add_buffer(w), bb = b.add_buffer(bias);
  b.add_op(fb::OpParams::Conv2D,
           fb::CreateConv2D(b.fbb(), cv.s.kernel, cv.s.kernel, cv.s.stride, cv.s.stride, cv.pad_top, cv.pad_left,
                            cv.pad_bottom, cv.pad_right, c, wb, bb, cv.s.activation)
               .Union(),
           {in}, {out}, "grouped");
  return b.finish({in}, {out});
}

// The reference executor's output for an NHWC input, back in NHWC.
std::vector<float> reference_nhwc(const std::vector<uint8_t>& file, const Conv& cv, const std::vector<float>& nhwc) {
  const int oc = cv.out_channels();
  std::map<std::string, test::ReferenceOutput> outputs;
  const Status st = test::run_reference_nhwc(file, nhwc, &outputs);
  REQUIRE_MESSAGE(st.ok(), st.to_string());
  const std::vector<float>& o = outputs.at("output").data;
  std::vector<float> out(o.size());
  for (int y = 0; y < cv.oh; ++y)
    for (int x = 0; x < cv.ow; ++x)
      for (int ch = 0; ch < oc; ++ch) out[(y * cv.ow + x) * oc + ch] = o[(ch * cv.oh + y) * cv.ow + x];
  return out;
}

// The grouped conv's output (channel c*m + k) in blocked order (channel k*C + c).
std::vector<float> blocked(const std::vector<float>& grouped, const Conv& cv) {
  const int m = cv.s.multiplier, c = cv.s.c, oc = cv.out_channels();
  std::vector<float> out(grouped.size());
  for (size_t p = 0; p < grouped.size() / static_cast<size_t>(oc); ++p)
    for (int ch = 0; ch < c; ++ch)
      for (int k = 0; k < m; ++k) out[p * oc + k * c + ch] = grouped[p * oc + ch * m + k];
  return out;
}

const Shape kShapes[] = {
    {7, 9, 13, 2, 3, 1, fb::Activation::NONE},   // stride 1: pads 1,1,1,1
    {8, 11, 13, 2, 3, 2, fb::Activation::NONE},  // stride 2: pads 0,1,1,1 (top 0, bottom 1)
    {9, 10, 6, 2, 3, 2, fb::Activation::RELU},   // stride 2: pads 1,0,1,1 (left 0, right 1)
    {5, 7, 3, 2, 2, 1, fb::Activation::NONE},    // even kernel: pads 0,0,1,1
    {6, 5, 7, 3, 3, 1, fb::Activation::NONE},    // three multiples
};

TEST_CASE("depthwise multiplier: blocked outputs match the grouped conv they stand for, at 1 and 2 threads") {
  auto rng = test::make_rng(0xD3);
  const bool fp16 = fp16_arithmetic_supported();
  if (!fp16) MESSAGE("this CPU has no FP16 arithmetic: the fp16 sessions are not run here (the arm64 suite runs them)");
  for (const Shape& s : kShapes) {
    const Conv cv = make_conv(s, rng);
    CAPTURE(s.h);
    CAPTURE(s.w);
    CAPTURE(s.c);
    CAPTURE(s.multiplier);
    CAPTURE(s.kernel);
    CAPTURE(s.stride);
    const std::vector<float> input = test::random_floats(rng, static_cast<size_t>(s.h * s.w * s.c), -1.0f, 1.0f);
    const std::vector<float> want = blocked(reference_nhwc(grouped_file(cv), cv, input), cv);
    double max_ref = 0.0;
    for (float v : want) max_ref = std::max(max_ref, std::fabs(static_cast<double>(v)));
    REQUIRE(max_ref > 0.0);
    // The reference executor's own depthwise loops read the blocked file the same way.
    const std::vector<float> ref_dw = reference_nhwc(depthwise_file(cv), cv, input);
    CHECK(ref_dw == want);

    for (bool half_weights : {false, true}) {
      FileOptions o;
      o.half_weights = half_weights;
      const std::vector<uint8_t> file = depthwise_file(cv, o);
      for (Precision precision : {Precision::kFp32, Precision::kFp16}) {
        if (precision == Precision::kFp16 && !fp16) continue;
        // fp32 sums the same products in another order; fp16 rounds inputs, products and sums
        // (2^-11 relative each): either way far below the O(1) error of a wrong channel or tap.
        const double tolerance = precision == Precision::kFp32 ? 1e-5 * (1.0 + max_ref) : 1e-2 * max_ref;
        for (int threads : {1, 2}) {
          INFO("weights " << (half_weights ? "fp16" : "fp32") << ", precision " << precision_name(precision) << ", threads "
                          << threads);
          const test::SessionRun run = test::run_fixed_threads(file, threads, precision, input, 2);
          REQUIRE(run.output.size() == want.size());
          double max_err = 0.0;
          size_t worst = 0;
          for (size_t i = 0; i < want.size(); ++i) {
            const double err = std::fabs(static_cast<double>(run.output[i]) - want[i]);
            if (err > max_err) {
              max_err = err;
              worst = i;
            }
          }
          CHECK_MESSAGE(max_err <= tolerance, "max|err| " << max_err << " at element " << worst << " (got " << run.output[worst]
                                                          << ", want " << want[worst] << "), tolerance " << tolerance);
        }
      }
    }
  }
}

TEST_CASE("depthwise multiplier: each multiple is one parallel region") {
  auto rng = test::make_rng(0xD4);
  for (int m : {1, 2, 3}) {
    // Large enough (2^18 multiply-adds at m = 1) for the session to run it on the pool.
    const Conv cv = make_conv({48, 48, 16, m, 3, 1, fb::Activation::NONE}, rng);
    const std::vector<float> input = test::random_floats(rng, 48 * 48 * 16, -1.0f, 1.0f);
    const test::SessionRun one = test::run_fixed_threads(depthwise_file(cv), 1, Precision::kFp32, input, 2);
    const test::SessionRun two = test::run_fixed_threads(depthwise_file(cv), 2, Precision::kFp32, input, 2);
    CAPTURE(m);
    CHECK(one.regions == 0.0);
    if (two.threads == 1) {  // a one-core machine caps the request
      MESSAGE("one core only: the session runs on the caller's thread");
      CHECK(two.regions == 0.0);
    } else {  // m operators, and the frame's end sending the workers to sleep
      CHECK(two.regions == static_cast<double>(m + 1));
    }
  }
}

TEST_CASE("depthwise multiplier: the loader rejects a bad multiplier or buffer size, naming it") {
  auto rng = test::make_rng(0xD5);
  const Conv cv = make_conv({7, 9, 13, 2, 3, 1, fb::Activation::NONE}, rng);  // 7x9 output, 26 channels
  struct Case {
    FileOptions options;
    const char* message;
  };
  auto opts = [](std::optional<int> multiplier, int out_channels, size_t weights, size_t bias, uint32_t version) {
    FileOptions o;
    o.multiplier = multiplier;
    o.out_channels = out_channels;
    o.weight_elements = weights;
    o.bias_elements = bias;
    o.schema_version = version;
    return o;
  };
  const Case cases[] = {
      {opts(0, 0, 0, 0, 0), "multiplier 0 is out of range 1..16"},
      {opts(-1, 0, 0, 0, 0), "multiplier -1 is out of range 1..16"},
      {opts(17, 0, 0, 0, 0), "multiplier 17 is out of range 1..16"},
      // The weights of one multiple only.
      {opts(std::nullopt, 0, 9 * 13, 0, 0), "weights buffer 0 (FLOAT32) holds 468 bytes, expected 936 (234 elements)"},
      {opts(std::nullopt, 0, 0, 13, 0), "bias buffer 1 (FLOAT32) holds 52 bytes, expected 104 (26 elements)"},
      // Output channels must be C * multiplier.
      {opts(std::nullopt, 13, 0, 0, 0), "output shape [1,7,9,13], expected [1,7,9,26]"},
      {opts(3, 0, 0, 0, 0), "output shape [1,7,9,26], expected [1,7,9,39]"},
      {opts(std::nullopt, 0, 0, 0, kSchemaVersionHalfWeights), "multiplier 2 needs schema_version 4, the file says 3"},
  };
  for (const Case& c : cases) {
    const std::vector<uint8_t> file = depthwise_file(cv, c.options);
    std::unique_ptr<Model> model;
    const Status st = Model::load_buffer(file.data(), file.size(), &model);
    INFO(st.to_string());
    CHECK(st.code() == StatusCode::kInvalidModel);
    CHECK(st.message().find("op 0 'dw' (DepthwiseConv2D)") != std::string::npos);
    CHECK(st.message().find(c.message) != std::string::npos);
  }
  {
    Conv plain = cv;
    plain.s.multiplier = 1;
    plain.weights.resize(9 * 13);
    plain.bias.resize(13);
    // A file written before the field existed (schema_version 1) still loads: multiplier 1.
    FileOptions old;
    old.schema_version = kSchemaVersionBase;
    const std::vector<uint8_t> file = depthwise_file(plain, old);
    std::unique_ptr<Model> model;
    const Status st = Model::load_buffer(file.data(), file.size(), &model);
    CHECK_MESSAGE(st.ok(), st.to_string());
    if (st.ok()) CHECK(model->graph().ops()->Get(0)->params_as_DepthwiseConv2D()->multiplier() == 1);
  }
}

}  // namespace
}  // namespace egp

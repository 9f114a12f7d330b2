// fp16 weight storage (`egopose convert --precision fp16`): the half encoding rounds to nearest
// even, the loader checks FLOAT16 buffers like every other field (size, finiteness, the schema
// version that introduced them, truncation), and a session computes the same outputs from fp16
// weights as from the fp32 file holding the same (widened) values.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "base/half_float.h"
#include "runtime/format/file_header.h"
#include "runtime/session.h"
#include "tests/support/egp_builder.h"
#include "tests/support/test_random.h"

namespace egp {
namespace {

// The magnitude-adjacent halves of a finite half h (same sign).
float half_up(uint16_t h) { return half_bits_to_float(static_cast<uint16_t>(h + 1)); }
float half_down(uint16_t h) { return half_bits_to_float(static_cast<uint16_t>(h - 1)); }

TEST_CASE("half: every half widens to a float that narrows back to the same bits") {
  for (uint32_t h = 0; h < 0x10000u; ++h) {
    const uint16_t bits = static_cast<uint16_t>(h);
    const float f = half_bits_to_float(bits);
    if ((bits & 0x7c00u) == 0x7c00u && (bits & 0x3ffu)) {
      CHECK(std::isnan(f));
      CHECK(!half_bits_finite(float_to_half_bits(f)));
      continue;
    }
    if (float_to_half_bits(f) != bits) FAIL_CHECK("half 0x" << std::hex << h << " -> " << f << " -> 0x" << float_to_half_bits(f));
  }
  CHECK(half_bits_to_float(0x3c00) == 1.0f);
  CHECK(half_bits_to_float(0x7bff) == kHalfMax);
  CHECK(half_bits_to_float(0x0001) == std::ldexp(1.0f, -24));
  CHECK(half_bits_to_float(0x8400) == -std::ldexp(1.0f, -14));
}

TEST_CASE("half: narrowing rounds to the nearest half, ties to even, and saturates to Inf past 65504") {
  CHECK(float_to_half_bits(65519.0f) == 0x7bff);
  CHECK(float_to_half_bits(65520.0f) == 0x7c00);  // the tie between 65504 and 2^16 goes to the even (Inf)
  CHECK(float_to_half_bits(-1e10f) == 0xfc00);
  CHECK(float_to_half_bits(std::ldexp(1.0f, -25)) == 0x0000);  // tie between 0 and 2^-24: even
  CHECK(float_to_half_bits(std::nextafter(std::ldexp(1.0f, -25), 1.0f)) == 0x0001);
  CHECK(float_to_half_bits(1.0f + std::ldexp(1.0f, -11)) == 0x3c00);        // tie, 0x3c00 is even
  CHECK(float_to_half_bits(1.0f + 3 * std::ldexp(1.0f, -11)) == 0x3c02);    // tie, 0x3c01 is odd
  CHECK(float_to_half_bits(-0.0f) == 0x8000);
  CHECK(float_to_half_bits(std::numeric_limits<float>::infinity()) == 0x7c00);

  // Random floats over the whole half range (normal and subnormal): the chosen half is at least as
  // close as both neighbours, and on a tie it has an even mantissa.
  auto rng = test::make_rng(0x4A1F);
  for (int i = 0; i < 200000; ++i) {
    const float f = std::ldexp(test::random_float(rng, -1.0f, 1.0f), test::random_int(rng, -26, 15));  // |f| < 2^15
    const uint16_t h = float_to_half_bits(f);
    REQUIRE(half_bits_finite(h));
    const double got = half_bits_to_float(h), err = std::fabs(got - f);
    if ((h & 0x7fffu) != 0) CHECK(err <= std::fabs(static_cast<double>(half_down(h)) - f));
    if ((h & 0x7fffu) != 0x7bffu) {
      const double up_err = std::fabs(static_cast<double>(half_up(h)) - f);
      CHECK(err <= up_err);
      if (err == up_err) CHECK((h & 1u) == 0);
    }
  }
}

// input [1,4,4,2] -> 1x1 conv (2->3, bias) -> output [1,4,4,3]; the weights as any bytes, the
// bias as halves.
std::vector<uint8_t> raw_conv_file(const std::vector<uint8_t>& weights, fb::DataType dtype,
                                   const std::vector<uint16_t>& bias, uint32_t schema_version = 0) {
  test::EgpBuilder b;
  const int in = b.add_tensor("input", {1, 4, 4, 2}, {1, 2, 4, 4});
  const int out = b.add_tensor("output", {1, 4, 4, 3});
  const int w = b.add_raw_buffer(weights, dtype);
  const int bi = b.add_half_buffer(bias);
  b.add_op(fb::OpParams::Conv2D, fb::CreateConv2D(b.fbb(), 1, 1, 1, 1, 0, 0, 0, 0, 1, w, bi).Union(), {in}, {out}, "conv");
  return b.finish({in}, {out}, schema_version);
}

std::vector<uint8_t> half_conv_file(const std::vector<uint16_t>& weights, const std::vector<uint16_t>& bias,
                                    uint32_t schema_version = 0) {
  std::vector<uint8_t> bytes;
  for (uint16_t h : weights) {
    bytes.push_back(static_cast<uint8_t>(h));
    bytes.push_back(static_cast<uint8_t>(h >> 8));
  }
  return raw_conv_file(bytes, fb::DataType::FLOAT16, bias, schema_version);
}

std::vector<uint8_t> float_conv_file(const std::vector<float>& weights, const std::vector<float>& bias) {
  test::EgpBuilder b;
  const int in = b.add_tensor("input", {1, 4, 4, 2}, {1, 2, 4, 4});
  const int out = b.add_tensor("output", {1, 4, 4, 3});
  const int w = b.add_buffer(weights);
  const int bi = b.add_buffer(bias);
  b.add_op(fb::OpParams::Conv2D, fb::CreateConv2D(b.fbb(), 1, 1, 1, 1, 0, 0, 0, 0, 1, w, bi).Union(), {in}, {out}, "conv");
  return b.finish({in}, {out});
}

std::vector<uint16_t> halves_of(const std::vector<float>& v) {
  std::vector<uint16_t> h;
  for (float x : v) h.push_back(float_to_half_bits(x));
  return h;
}

std::vector<float> widened(const std::vector<uint16_t>& h) {
  std::vector<float> v;
  for (uint16_t x : h) v.push_back(half_bits_to_float(x));
  return v;
}

Status load(const std::vector<uint8_t>& bytes, std::unique_ptr<Model>* m = nullptr) {
  std::unique_ptr<Model> local;
  return Model::load_buffer(bytes.data(), bytes.size(), m ? m : &local);
}

TEST_CASE("fp16 weights: a FLOAT16 file loads, and its session matches the fp32 file of the widened weights") {
  auto rng = test::make_rng(0x16F);
  const std::vector<uint16_t> w = halves_of(test::random_floats(rng, 6)), bias = halves_of(test::random_floats(rng, 3));
  std::unique_ptr<Model> half_model, float_model;
  Status st = load(half_conv_file(w, bias), &half_model);
  REQUIRE_MESSAGE(st.ok(), st.to_string());
  CHECK(half_model->has_half_weights());
  CHECK(half_model->buffer_dtype(0) == fb::DataType::FLOAT16);
  CHECK(half_model->buffer_elements(0) == 6);
  CHECK(half_model->buffer_floats(0) == nullptr);
  st = load(float_conv_file(widened(w), widened(bias)), &float_model);
  REQUIRE_MESSAGE(st.ok(), st.to_string());
  CHECK(!float_model->has_half_weights());

  const std::vector<float> input = test::random_floats(rng, 32);
  SessionOptions fp32;
  fp32.precision = Precision::kFp32;
  std::unique_ptr<Session> a, b;
  REQUIRE(Session::create(*half_model, fp32, &a).ok());
  REQUIRE(Session::create(*float_model, fp32, &b).ok());
  CHECK(a->precision() == Precision::kFp32);
  REQUIRE(a->run(input.data(), input.size()).ok());
  REQUIRE(b->run(input.data(), input.size()).ok());
  REQUIRE(a->output(0).elements == 48);
  for (size_t i = 0; i < 48; ++i) CHECK(a->output(0).data[i] == b->output(0).data[i]);
}

TEST_CASE("fp16 weights: auto picks fp32 without FP16 arithmetic, and fp16 there is a clear error") {
  std::unique_ptr<Model> m;
  REQUIRE(load(half_conv_file(halves_of({1, 2, 3, 4, 5, 6}), halves_of({0, 0, 0})), &m).ok());
  std::unique_ptr<Session> s;
  SessionOptions automatic;
  REQUIRE(Session::create(*m, automatic, &s).ok());
  CHECK(s->precision() == (fp16_arithmetic_supported() ? Precision::kFp16 : Precision::kFp32));
  SessionOptions fp16;
  fp16.precision = Precision::kFp16;
  const Status st = Session::create(*m, fp16, &s);
  if (fp16_arithmetic_supported()) {
    CHECK(st.ok());
  } else {
    CHECK(st.code() == StatusCode::kUnsupported);
    CHECK(st.message().find("precision fp16") != std::string::npos);
  }
  SessionOptions unknown;
  unknown.precision = static_cast<Precision>(9);
  CHECK(Session::create(*m, unknown, &s).code() == StatusCode::kInvalidArgument);
}

TEST_CASE("fp16 weights: bad FLOAT16 buffers are rejected, naming the buffer and what is wrong") {
  const std::vector<uint16_t> w = halves_of({1, 2, 3, 4, 5, 6}), bias = halves_of({0.5f, 0.25f, 0.125f});
  struct Case {
    std::vector<uint16_t> weights;
    uint32_t schema_version;
    const char* message;
  };
  std::vector<uint16_t> nan = w, inf = w, shorter(w.begin(), w.end() - 1);
  nan[4] = 0x7e01;
  inf[2] = 0xfc00;
  const Case cases[] = {
      {nan, 0, "buffer 0: FLOAT16 element 4 is NaN"},
      {inf, 0, "buffer 0: FLOAT16 element 2 is Inf (bits 0xfc00)"},
      {shorter, 0, "weights buffer 0 (FLOAT16) holds 10 bytes, expected 12 (6 elements)"},
      {w, kSchemaVersionCopy, "buffer 0: FLOAT16 weights need schema_version 3, the file says 2"},
  };
  for (const Case& c : cases) {
    const Status st = load(half_conv_file(c.weights, bias, c.schema_version));
    INFO(st.to_string());
    CHECK(st.code() == StatusCode::kInvalidModel);
    CHECK(st.message().find(c.message) != std::string::npos);
  }

  // An odd byte count is not a whole number of halves; INT8 is reserved.
  Status st = load(raw_conv_file(std::vector<uint8_t>(11, 0), fb::DataType::FLOAT16, bias));
  CHECK(st.code() == StatusCode::kInvalidModel);
  CHECK(st.message().find("buffer 0: size 11 is not a whole number of halves") != std::string::npos);
  st = load(raw_conv_file(std::vector<uint8_t>(6, 0), fb::DataType::INT8, bias));
  CHECK(st.code() == StatusCode::kUnsupported);
  CHECK(st.message().find("buffer 0: dtype INT8") != std::string::npos);

  // Every truncation fails cleanly.
  const std::vector<uint8_t> good = half_conv_file(w, bias);
  REQUIRE(load(good).ok());
  for (size_t n = 0; n < good.size(); ++n) {
    const std::vector<uint8_t> cut(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n));
    INFO("length " << n);
    CHECK(!load(cut).ok());
  }
}

}  // namespace
}  // namespace egp

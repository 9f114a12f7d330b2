// GlobalAveragePool as the session runs it: the mean of each chunk of pixels, then their
// pixel-weighted sum, the chunks fixed by the shape. Checked against a double-precision mean
// for shapes of one chunk, of even chunks and of a short last chunk, bit for bit the same at 1 and
// 2 threads (the chunks do not depend on the thread count), with its parallel region counted at
// 2 threads, and in fp16 arithmetic where the CPU has it.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "runtime/precision.h"
#include "tests/support/egp_builder.h"
#include "tests/support/session_run.h"
#include "tests/support/test_random.h"

namespace egp {
namespace {

struct PoolShape {
  int h, w, c;
};

// input [1,H,W,C] -> GlobalAveragePool -> output [1,1,1,C]
std::vector<uint8_t> pool_file(const PoolShape& s) {
  test::EgpBuilder b;
  const int in = b.add_tensor("input", {1, s.h, s.w, s.c}, {1, s.c, s.h, s.w});
  const int out = b.add_tensor("output", {1, 1, 1, s.c}, {1, s.c, 1, 1});
  b.add_op(fb::OpParams::GlobalAveragePool, fb::CreateGlobalAveragePool(b.fbb()).Union(), {in}, {out}, "squeeze");
  return b.finish({in}, {out});
}

const PoolShape kPoolShapes[] = {
    {128, 128, 32},  // the first block's squeeze: 8 chunks of 2048 pixels
    {33, 31, 5},     // 1023 pixels: 3 chunks of 341, too few values to be worth the pool
    {23, 45, 17},    // 1035 pixels: 4 chunks, the last one 2 pixels short
    {16, 16, 40},    // 256 pixels: one chunk
    {1, 1, 3},
};

TEST_CASE("global average pool: pixel chunks give the mean, the same bits at 1 and 2 threads") {
  auto rng = test::make_rng(0x6A9);
  const bool fp16 = fp16_arithmetic_supported();
  if (!fp16) MESSAGE("this CPU has no FP16 arithmetic: the fp16 sessions are not run here (the arm64 suite runs them)");
  for (const PoolShape& s : kPoolShapes) {
    CAPTURE(s.h);
    CAPTURE(s.w);
    CAPTURE(s.c);
    const size_t pixels = static_cast<size_t>(s.h) * static_cast<size_t>(s.w), c = static_cast<size_t>(s.c);
    // Offset from zero, so a chunk counted twice or left out moves the mean by far more than rounding.
    const std::vector<float> input = test::random_floats(rng, pixels * c, 0.5f, 2.0f);
    std::vector<double> want(c, 0.0);
    for (size_t p = 0; p < pixels; ++p)
      for (size_t ch = 0; ch < c; ++ch) want[ch] += input[p * c + ch];
    for (double& m : want) m /= static_cast<double>(pixels);
    const std::vector<uint8_t> file = pool_file(s);
    for (Precision precision : {Precision::kFp32, Precision::kFp16}) {
      if (precision == Precision::kFp16 && !fp16) continue;
      INFO("precision " << std::string(precision_name(precision)));
      // An fp16 session converts its input and its outputs in one region each.
      const double conversions = precision == Precision::kFp16 ? 2.0 : 0.0;
      // fp16 rounds the inputs, each chunk's mean and the result (2^-11 relative each).
      const double tolerance = precision == Precision::kFp32 ? 2e-6 : 3e-3;
      const test::SessionRun one = test::run_fixed_threads(file, 1, precision, input);
      const test::SessionRun two = test::run_fixed_threads(file, 2, precision, input);
      REQUIRE(one.output.size() == c);
      for (size_t ch = 0; ch < c; ++ch)
        CHECK_MESSAGE(std::fabs(one.output[ch] - want[ch]) <= tolerance * want[ch],
                      "channel " << ch << ": got " << one.output[ch] << ", want " << want[ch]);
      CHECK(one.output == two.output);
      CHECK(one.regions == 0.0);
      if (two.threads == 1) {
        MESSAGE("one core only: the session runs on the caller's thread");
      } else if (pixels >= 512 && pixels * c >= (size_t{1} << 14)) {
        CHECK(two.regions == conversions + 2.0);  // the chunks, then the frame's end sending the workers to sleep
      } else {
        CHECK(two.regions == conversions + 1.0);
      }
    }
  }
}

}  // namespace
}  // namespace egp

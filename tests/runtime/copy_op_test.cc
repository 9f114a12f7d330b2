// The Copy op: the loader rejects pieces that would read or write outside their tensors or not
// cover the output; a valid Copy (transpose + concat of two inputs) runs exactly at 1 and 2
// threads through the session, over floats and (where the CPU has FP16 arithmetic) halves.
#include <doctest/doctest.h>

#include <numeric>
#include <string>

#include "runtime/precision.h"
#include "runtime/session.h"
#include "tests/support/egp_builder.h"
#include "tests/support/session_run.h"

namespace egp {
namespace {

struct PieceSpec {
  int input;
  std::vector<int32_t> dims;
  int64_t src_offset;
  std::vector<int64_t> src_strides;
  int64_t dst_offset;
  std::vector<int64_t> dst_strides;
};

// input [1,2,3,4] (NHWC bytes 0..23) and its double -> Copy -> output [2,1,... ] = [48]
std::vector<uint8_t> copy_file(const std::vector<PieceSpec>& specs, int32_t out_elements = 48) {
  test::EgpBuilder b;
  const int in = b.add_tensor("input", {1, 2, 3, 4}, {1, 4, 2, 3});
  const int twice = b.add_tensor("twice", {1, 2, 3, 4});
  const int out = b.add_tensor("output", {1, out_elements, 1});
  b.add_op(fb::OpParams::Add, fb::CreateAdd(b.fbb()).Union(), {in, in}, {twice}, "double");
  std::vector<flatbuffers::Offset<fb::CopyPiece>> pieces;
  for (const PieceSpec& p : specs) {
    pieces.push_back(fb::CreateCopyPiece(b.fbb(), p.input, b.fbb().CreateVector(p.dims), p.src_offset,
                                         b.fbb().CreateVector(p.src_strides), p.dst_offset,
                                         b.fbb().CreateVector(p.dst_strides)));
  }
  b.add_op(fb::OpParams::Copy, fb::CreateCopy(b.fbb(), b.fbb().CreateVector(pieces)).Union(), {in, twice}, {out}, "copy");
  return b.finish({in}, {out});
}

// Both inputs transposed (24 = [6 pixels, 4 channels] -> [4, 6]) and stacked: out[k][c][p].
std::vector<PieceSpec> transpose_concat() {
  return {{0, {4, 6}, 0, {1, 4}, 0, {6, 1}}, {1, {4, 6}, 0, {1, 4}, 24, {6, 1}}};
}

Status load(const std::vector<uint8_t>& f, std::unique_ptr<Model>* m) { return Model::load_buffer(f.data(), f.size(), m); }

TEST_CASE("copy: a transpose + concat of two inputs runs exactly at 1 and 2 threads, in fp32 and fp16") {
  const std::vector<uint8_t> f = copy_file(transpose_concat());
  std::vector<float> x(24);
  std::iota(x.begin(), x.end(), 0.0f);  // 0..47 after doubling: exact in halves too
  const bool fp16 = fp16_arithmetic_supported();
  if (!fp16) MESSAGE("this CPU has no FP16 arithmetic: the fp16 sessions are not run here (the arm64 suite runs them)");
  for (Precision precision : {Precision::kFp32, Precision::kFp16}) {
    if (precision == Precision::kFp16 && !fp16) continue;
    for (int threads : {1, 2}) {
      INFO("precision " << std::string(precision_name(precision)) << ", threads " << threads);
      const test::SessionRun run = test::run_fixed_threads(f, threads, precision, x);
      REQUIRE(run.output.size() == 48);
      for (int k = 0; k < 2; ++k)
        for (int c = 0; c < 4; ++c)
          for (int p = 0; p < 6; ++p) CHECK(run.output[(k * 4 + c) * 6 + p] == x[p * 4 + c] * (k + 1));
    }
  }
}

TEST_CASE("copy: the loader rejects pieces outside their tensors or not covering the output") {
  struct Bad {
    const char* what;
    std::vector<PieceSpec> pieces;
    int32_t out_elements;
    const char* message;
  };
  std::vector<Bad> cases = {
      {"reads past the input", {{0, {4, 6}, 1, {1, 4}, 0, {6, 1}}, {1, {4, 6}, 0, {1, 4}, 24, {6, 1}}}, 48, "reads outside"},
      {"negative stride before the start", {{0, {4, 6}, 0, {-1, 4}, 0, {6, 1}}, {1, {4, 6}, 0, {1, 4}, 24, {6, 1}}}, 48, "reads outside"},
      {"writes past the output", {{0, {4, 6}, 0, {1, 4}, 0, {6, 1}}, {1, {4, 6}, 0, {1, 4}, 25, {6, 1}}}, 48, "writes outside"},
      {"covers half the output", {{0, {4, 6}, 0, {1, 4}, 0, {6, 1}}}, 48, "copy 24 elements into an output of 48"},
      {"names a fourth input", {{3, {4, 6}, 0, {1, 4}, 0, {6, 1}}, {1, {4, 6}, 0, {1, 4}, 24, {6, 1}}}, 48, "not one of the op's inputs"},
      {"has no dims", {{0, {}, 0, {}, 0, {}}}, 48, "needs 1..6 dims"},
      {"has a zero dimension", {{0, {0, 6}, 0, {1, 4}, 0, {6, 1}}}, 48, "out of range"},
      {"has an absurd offset", {{0, {4, 6}, int64_t{1} << 62, {1, 4}, 0, {6, 1}}, {1, {4, 6}, 0, {1, 4}, 24, {6, 1}}}, 48, "offset"},
      {"has an absurd stride", {{0, {4, 6}, 0, {int64_t{1} << 40, 4}, 0, {6, 1}}, {1, {4, 6}, 0, {1, 4}, 24, {6, 1}}}, 48, "stride"},
  };
  for (const Bad& c : cases) {
    CAPTURE(c.what);
    std::unique_ptr<Model> model;
    const Status st = load(copy_file(c.pieces, c.out_elements), &model);
    CHECK(st.code() == StatusCode::kInvalidModel);
    CHECK_MESSAGE(st.message().find(c.message) != std::string::npos, st.message());
    CHECK(st.message().find("'copy' (Copy)") != std::string::npos);
  }
}

}  // namespace
}  // namespace egp

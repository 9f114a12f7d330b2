// Loading rejects every kind of broken file with a message naming what is wrong, and never
// crashes: truncations at every length, flipped bits, offsets past the end, absurd shapes.
#include <doctest/doctest.h>

#include <cstring>

#include "runtime/format/file_header.h"
#include "runtime/model.h"
#include "tests/support/egp_builder.h"
#include "tests/support/test_random.h"

namespace egp {
namespace {

// input [1,4,4,2] -> 1x1 conv (2->3, bias) -> output [1,4,4,3]
std::vector<uint8_t> tiny_conv_file(std::vector<int32_t> out_shape = {1, 4, 4, 3}, int weight_floats = 6) {
  test::EgpBuilder b;
  const int in = b.add_tensor("input", {1, 4, 4, 2}, {1, 2, 4, 4});
  const int out = b.add_tensor("output", out_shape);
  const int w = b.add_buffer(std::vector<float>(static_cast<size_t>(weight_floats), 0.5f));
  const int bias = b.add_buffer({0.1f, 0.2f, 0.3f});
  b.add_op(fb::OpParams::Conv2D, fb::CreateConv2D(b.fbb(), 1, 1, 1, 1, 0, 0, 0, 0, 1, w, bias).Union(), {in}, {out}, "conv");
  return b.finish({in}, {out});
}

Status load(const std::vector<uint8_t>& bytes) {
  std::unique_ptr<Model> m;
  return Model::load_buffer(bytes.data(), bytes.size(), &m);
}

TEST_CASE("a well-formed file loads") {
  std::vector<uint8_t> f = tiny_conv_file();
  std::unique_ptr<Model> m;
  REQUIRE(Model::load_buffer(f.data(), f.size(), &m).ok());
  CHECK(m->graph().ops()->size() == 1);
  CHECK(m->find_output("output") == 0);
  CHECK(m->buffer_floats(0)[0] == 0.5f);
}

TEST_CASE("bad magic, truncated header and empty input are rejected") {
  std::vector<uint8_t> f = tiny_conv_file();
  f[0] = 'X';
  Status s = load(f);
  CHECK(s.code() == StatusCode::kInvalidModel);
  CHECK(s.message().find("not an .egp file") != std::string::npos);
  CHECK(load(std::vector<uint8_t>(10, 0)).code() == StatusCode::kInvalidModel);
  CHECK(!load({}).ok());
}

TEST_CASE("every truncation of a valid file is rejected cleanly") {
  const std::vector<uint8_t> f = tiny_conv_file();
  for (size_t n = 0; n < f.size(); ++n) {
    std::vector<uint8_t> cut(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(n));
    INFO("length " << n);
    CHECK(!load(cut).ok());
  }
}

TEST_CASE("header offsets past the end name the field") {
  std::vector<uint8_t> f = tiny_conv_file();
  FileHeader h;
  REQUIRE(decode_file_header(f.data(), f.size(), &h));
  FileHeader bad = h;
  bad.weights_size = h.weights_size + 4096;
  encode_file_header(bad, f.data());
  Status s = load(f);
  CHECK(s.message().find("weights_offset/weights_size") != std::string::npos);
  bad = h;
  bad.graph_size = ~uint64_t{0};  // would overflow offset + size
  encode_file_header(bad, f.data());
  CHECK(load(f).message().find("graph_offset/graph_size") != std::string::npos);
  bad = h;
  bad.schema_version = kSchemaVersion + 1;
  encode_file_header(bad, f.data());
  CHECK(load(f).message().find("schema_version") != std::string::npos);
}

TEST_CASE("semantic errors name the op and the field") {
  Status s = load(tiny_conv_file({1, 4, 4, 5}, 10));  // bias holds 3, output wants 5
  CHECK(s.code() == StatusCode::kInvalidModel);
  CHECK(s.message().find("'conv'") != std::string::npos);
  CHECK(s.message().find("bias") != std::string::npos);
  s = load(tiny_conv_file({1, 4, 4, 3}, 5));  // weights too small
  CHECK(s.message().find("weights buffer") != std::string::npos);
  s = load(tiny_conv_file({1, 5, 4, 3}));  // wrong output height
  CHECK(s.message().find("output shape") != std::string::npos);
}

TEST_CASE("absurd shapes and bad views are rejected") {
  {
    test::EgpBuilder b;
    const int in = b.add_tensor("input", {1, 100000, 100000, 64});
    CHECK(load(b.finish({in}, {in})).message().find("absurdly large") != std::string::npos);
  }
  {
    test::EgpBuilder b;
    const int in = b.add_tensor("input", {1, 0, 4, 4});
    CHECK(load(b.finish({in}, {in})).message().find("dimension 0") != std::string::npos);
  }
  {
    test::EgpBuilder b;
    const int in = b.add_tensor("input", {1, 2, 2, 4});
    const int base = b.add_tensor("base", {1, 10, 4});
    const int v = b.add_tensor("view", {1, 2, 2, 4}, {}, base, 30);  // 30 + 16 > 40
    b.add_op(fb::OpParams::Swish, fb::CreateSwish(b.fbb()).Union(), {in}, {v}, "swish");
    CHECK(load(b.finish({in}, {base})).message().find("view_offset") != std::string::npos);
  }
}

TEST_CASE("ops that read tensors nobody produced, or produce one twice, are rejected") {
  {
    test::EgpBuilder b;
    const int in = b.add_tensor("input", {1, 2, 2, 4});
    const int ghost = b.add_tensor("ghost", {1, 2, 2, 4});
    const int out = b.add_tensor("out", {1, 2, 2, 4});
    b.add_op(fb::OpParams::Add, fb::CreateAdd(b.fbb()).Union(), {in, ghost}, {out}, "add");
    CHECK(load(b.finish({in}, {out})).message().find("used before it is produced") != std::string::npos);
  }
  {
    test::EgpBuilder b;
    const int in = b.add_tensor("input", {1, 2, 2, 4});
    const int out = b.add_tensor("out", {1, 2, 2, 4});
    b.add_op(fb::OpParams::Swish, fb::CreateSwish(b.fbb()).Union(), {in}, {out}, "a");
    b.add_op(fb::OpParams::Sigmoid, fb::CreateSigmoid(b.fbb()).Union(), {in}, {out}, "b");
    CHECK(load(b.finish({in}, {out})).message().find("produced twice") != std::string::npos);
  }
}

TEST_CASE("random bit flips never crash the loader") {
  const std::vector<uint8_t> f = tiny_conv_file();
  auto rng = test::make_rng(7);
  int rejected = 0;
  for (int i = 0; i < 3000; ++i) {
    std::vector<uint8_t> g = f;
    const int flips = test::random_int(rng, 1, 4);
    for (int k = 0; k < flips; ++k) g[static_cast<size_t>(test::random_int(rng, 0, static_cast<int>(g.size()) - 1))] ^= static_cast<uint8_t>(1u << test::random_int(rng, 0, 7));
    rejected += !load(g).ok();
  }
  // Flips in weight values or padding are legal files; most flips are not.
  CHECK(rejected > 0);
}

}  // namespace
}  // namespace egp

// Session: bad options and inputs are clear errors; NaN and Inf in the input propagate through
// every op without crashing; requested outputs skip the work nobody asked for.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "runtime/session.h"
#include "tests/support/tiny_graphs.h"

namespace egp {
namespace {

std::unique_ptr<Model> load(const std::vector<uint8_t>& file) {
  std::unique_ptr<Model> model;
  const Status st = Model::load_buffer(file.data(), file.size(), &model);
  REQUIRE_MESSAGE(st.ok(), st.to_string());
  return model;
}

TEST_CASE("session options and inputs are checked with messages that say what is wrong") {
  auto model = load(test::se_block_graph());
  std::unique_ptr<Session> s;
  SessionOptions bad_threads;
  bad_threads.threads = -1;
  Status st = Session::create(*model, bad_threads, &s);
  CHECK(st.code() == StatusCode::kInvalidArgument);
  CHECK(st.message().find("threads") != std::string::npos);
  SessionOptions bad_output;
  bad_output.outputs = {"no_such_output"};
  st = Session::create(*model, bad_output, &s);
  CHECK(st.message().find("no_such_output") != std::string::npos);

  REQUIRE(Session::create(*model, SessionOptions(), &s).ok());
  std::vector<float> wrong(s->input().elements + 1, 0.0f);
  st = s->run(wrong.data(), wrong.size());
  CHECK(st.code() == StatusCode::kInvalidArgument);
  CHECK(st.message().find("NHWC [1,5,5,8]") != std::string::npos);
  CHECK(s->run(nullptr, s->input().elements).code() == StatusCode::kInvalidArgument);
}

TEST_CASE("NaN and Inf in the input propagate without crashing, at 1 and 2 threads") {
  for (const auto& file : {test::conv_swish_pool_graph(), test::se_block_graph(), test::fusion_graph()}) {
    auto model = load(file);
    for (int threads : {1, 2}) {
      SessionOptions o;
      o.threads = threads;
      std::unique_ptr<Session> s;
      REQUIRE(Session::create(*model, o, &s).ok());
      const TensorView& in = s->input();
      for (size_t i = 0; i < in.elements; ++i) in.data[i] = 0.1f * static_cast<float>(i % 7);
      in.data[0] = std::numeric_limits<float>::quiet_NaN();
      in.data[in.elements - 1] = std::numeric_limits<float>::infinity();
      REQUIRE(s->run().ok());
      bool any_non_finite = false;
      for (size_t o_i = 0; o_i < s->output_count(); ++o_i) {
        const TensorView& out = s->output(o_i);
        for (size_t i = 0; i < out.elements; ++i) any_non_finite = any_non_finite || !std::isfinite(out.data[i]);
      }
      CHECK_MESSAGE(any_non_finite, "a NaN input vanished instead of propagating");
    }
  }
}

TEST_CASE("asking for one output runs only the ops it needs") {
  auto model = load(test::fusion_graph());
  std::unique_ptr<Session> all, fused_only;
  REQUIRE(Session::create(*model, SessionOptions(), &all).ok());
  SessionOptions o;
  o.outputs = {"fused"};
  REQUIRE(Session::create(*model, o, &fused_only).ok());
  CHECK(fused_only->enabled_op_count() < all->enabled_op_count());
  for (auto* s : {all.get(), fused_only.get()})
    for (size_t i = 0; i < s->input().elements; ++i) s->input().data[i] = 0.05f * static_cast<float>(i);
  REQUIRE(all->run().ok());
  REQUIRE(fused_only->run().ok());
  const TensorView& a = all->output(static_cast<size_t>(all->find_output("fused")));
  const TensorView& b = fused_only->output(static_cast<size_t>(fused_only->find_output("fused")));
  for (size_t i = 0; i < a.elements; ++i) CHECK(a.data[i] == b.data[i]);
}

}  // namespace
}  // namespace egp

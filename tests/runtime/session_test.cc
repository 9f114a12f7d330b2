// Session: bad options and inputs are clear errors (NaN and Inf in the input are refused, naming
// where); requested outputs skip the work nobody asked for.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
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

// Runs fn(session, threads) on a fresh session of each tiny graph at 1 and 2 threads.
void for_each_tiny_session(const std::function<void(Session&, int)>& fn) {
  for (const auto& file : {test::conv_swish_pool_graph(), test::se_block_graph(), test::fusion_graph()}) {
    auto model = load(file);
    for (int threads : {1, 2}) {
      SessionOptions o;
      o.threads = threads;
      std::unique_ptr<Session> s;
      REQUIRE(Session::create(*model, o, &s).ok());
      fn(*s, threads);
    }
  }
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

TEST_CASE("a NaN or Inf in the input is refused, naming where, finite inputs still run") {
  const float kBad[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                        -std::numeric_limits<float>::infinity()};
  for_each_tiny_session([&](Session& session, int threads) {
    Session* s = &session;
    const TensorView& in = s->input();
    const size_t c = static_cast<size_t>(in.shape[3]), w = static_cast<size_t>(in.shape[2]);
    for (float bad : kBad) {
      for (size_t i = 0; i < in.elements; ++i) in.data[i] = 0.1f * static_cast<float>(i % 7);
      // Two bad values: the message counts both and names the first (pixel (1, 2), channel 1).
      const size_t at = (1 * w + 2) * c + 1;
      in.data[at] = bad;
      in.data[in.elements - 1] = bad;
      const Status st = s->run();
      INFO("threads " << threads << ", value " << bad);
      REQUIRE_FALSE(st.ok());
      CHECK(st.code() == StatusCode::kInvalidArgument);
      CHECK_MESSAGE(st.message().find("2 non-finite value(s)") != std::string::npos, st.message());
      CHECK_MESSAGE(st.message().find("(y 1, x 2, channel 1)") != std::string::npos, st.message());
      in.data[at] = 0.5f;
      in.data[in.elements - 1] = 0.5f;
      CHECK(s->run().ok());
    }
  });
}

TEST_CASE("run() leaves the input as it was, so a second run() gives the same outputs") {
  // The arena planner once reused the input's bytes for later tensors: a second run() without
  // rewriting the input (egopose bench does that) ran on what the last op had left there.
  for_each_tiny_session([&](Session& session, int threads) {
    Session* s = &session;
    const TensorView& in = s->input();
    for (size_t i = 0; i < in.elements; ++i) in.data[i] = 0.03f * static_cast<float>(i % 11) - 0.1f;
    const std::vector<float> written(in.data, in.data + in.elements);
    REQUIRE(s->run().ok());
    INFO("threads " << threads);
    CHECK(std::equal(written.begin(), written.end(), in.data));
    std::vector<std::vector<float>> first;
    for (size_t k = 0; k < s->output_count(); ++k)
      first.emplace_back(s->output(k).data, s->output(k).data + s->output(k).elements);
    REQUIRE(s->run().ok());
    for (size_t k = 0; k < s->output_count(); ++k)
      CHECK(std::equal(first[k].begin(), first[k].end(), s->output(k).data));
  });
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

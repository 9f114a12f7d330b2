// The network's plan for 2 threads (the real model): the heads run as chains side by side, the
// writer-aware arena writes at most half the bytes over another thread's that the size-ordered
// one does, and a frame gives the same bits on 2 threads as on 1.
#include <doctest/doctest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "runtime/arena_plan.h"
#include "runtime/core_count.h"
#include "runtime/model.h"
#include "runtime/session.h"
#include "tests/support/test_random.h"

namespace egp {
namespace {

std::unique_ptr<Model> load_real_model() {
  std::unique_ptr<Model> model;
  const Status st = Model::load_file(EGP_REAL_MODEL, &model);
  REQUIRE_MESSAGE(st.ok(), st.to_string());
  return model;
}

TEST_CASE("thread plan: the network's 2-thread arena halves the bytes written over another thread's") {
  const auto model = load_real_model();
  ArenaPlanOptions counted;
  counted.count_cross_thread_writes = true;
  const ArenaPlan one = plan_arena(model->graph(), {}, counted);
  counted.threads = 2;
  const ArenaPlan two = plan_arena(model->graph(), {}, counted);
  MESSAGE("arena " << one.arena_bytes << " B at 1 thread, " << two.arena_bytes << " B at 2; writes over another thread's "
                   << two.cross_thread_write_bytes << " B per frame, " << two.cross_thread_write_bytes_by_size
                   << " B under the size-ordered plan");
  CHECK(one.cross_thread_write_bytes == 0);
  CHECK(two.cross_thread_write_bytes_by_size > 0);
  CHECK(two.cross_thread_write_bytes * 2 <= two.cross_thread_write_bytes_by_size);
  CHECK(two.arena_bytes <= 2 * one.arena_bytes + (1u << 20));
}

TEST_CASE("thread plan: at 2 threads the network's heads run as chains side by side, at 1 in graph order") {
  const auto model = load_real_model();
  const fb::Model& g = model->graph();
  for (const OpStep& step : plan_arena(g, {}).schedule.steps) CHECK(step.chain_count() == 0);
  ArenaPlanOptions two_threads;
  two_threads.threads = 2;
  const OpSchedule s = plan_arena(g, {}, two_threads).schedule;
  const OpStep* tail = nullptr;
  for (const OpStep& step : s.steps)
    if (step.chain_count()) {
      CHECK(tail == nullptr);  // one tail
      tail = &step;
    }
  REQUIRE(tail != nullptr);
  CHECK(tail == &s.steps.back());
  CHECK(tail->chain_count() >= 8);
  // Every head has ops in it, and the 32x32 level of each is a chain of its own.
  for (const char* head : {"/regressor/", "/classifier/", "/rotation_net/", "/translation_net/", "/hand_net/"}) {
    size_t ops = 0;
    for (uint32_t op : tail->ops) ops += g.ops()->Get(op)->name()->str().rfind(head, 0) == 0;
    INFO(head);
    CHECK(ops >= 8);
  }
  MESSAGE(tail->chain_count() << " chains, " << tail->ops.size() << " ops of " << g.ops()->size());
}

TEST_CASE("thread plan: a frame of the network gives the same bits on 2 threads as on 1") {
  const auto model = load_real_model();
  auto rng = test::make_rng(0x7B1);
  std::vector<float> input;
  std::vector<std::vector<float>> first;
  for (int threads : {1, 2}) {
    SessionOptions options;
    options.threads = threads;
    options.adapt_threads = false;
    options.precision = Precision::kFp32;
    std::unique_ptr<Session> session;
    const Status st = Session::create(*model, options, &session);
    REQUIRE_MESSAGE(st.ok(), st.to_string());
    if (threads == 2 && available_cores() >= 2) REQUIRE(session->threads() == 2);
    if (input.empty()) input = test::random_floats(rng, session->input().elements, -2.0f, 2.0f);
    for (int run = 0; run < 2; ++run) REQUIRE(session->run(input.data(), input.size()).ok());
    for (size_t o = 0; o < session->output_count(); ++o) {
      const TensorView& out = session->output(o);
      if (threads == 1) {
        first.emplace_back(out.data, out.data + out.elements);
        continue;
      }
      INFO("output " << out.name);
      CHECK(std::equal(first[o].begin(), first[o].end(), out.data));
    }
  }
}

}  // namespace
}  // namespace egp

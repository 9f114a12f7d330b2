// The op schedule: a tail of independent chains runs side by side at 2+ threads, dealt to the
// threads in balanced shares; every op comes after the ops it reads; and a session running such
// a step gives the same bits at 1 and 2 threads and matches the reference executor.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "runtime/arena_plan.h"
#include "runtime/model.h"
#include "runtime/op_cost.h"
#include "runtime/op_schedule.h"
#include "tests/support/egp_builder.h"
#include "tests/support/egp_reference_executor.h"
#include "tests/support/session_run.h"
#include "tests/support/test_random.h"

namespace egp {
namespace {

constexpr int kSide = 16, kTrunk = 32, kBranch = 4, kBranches = 9;

// input [1,16,16,32] -> 3x3 conv (the trunk) -> `branches` chains of two 1x1 convs, each its own
// output, as the heads are; branch k has 4 + k output channels in its first conv, so the chains'
// costs differ.
std::vector<uint8_t> branches_graph(std::mt19937_64& rng, int branches = kBranches) {
  test::EgpBuilder b;
  const int in = b.add_tensor("input", {1, kSide, kSide, kTrunk}, {1, kTrunk, kSide, kSide});
  const int trunk = b.add_tensor("trunk", {1, kSide, kSide, kTrunk});
  const int wt = b.add_buffer(test::random_floats(rng, kTrunk * 9 * kTrunk, -0.1f, 0.1f));
  b.add_op(fb::OpParams::Conv2D,
           fb::CreateConv2D(b.fbb(), 3, 3, 1, 1, 1, 1, 1, 1, 1, wt, -1, fb::Activation::SWISH).Union(), {in}, {trunk}, "trunk");
  std::vector<int32_t> outputs;
  for (int k = 0; k < branches; ++k) {
    const std::string name = "branch" + std::to_string(k);
    const int mid_c = 4 + k;
    const int mid = b.add_tensor(name + "_mid", {1, kSide, kSide, mid_c});
    const int out = b.add_tensor(name, {1, kSide, kSide, kBranch}, {1, kBranch, kSide, kSide});
    const int w1 = b.add_buffer(test::random_floats(rng, static_cast<size_t>(mid_c * kTrunk), -0.2f, 0.2f));
    const int w2 = b.add_buffer(test::random_floats(rng, static_cast<size_t>(kBranch * mid_c), -0.5f, 0.5f));
    b.add_op(fb::OpParams::Conv2D, fb::CreateConv2D(b.fbb(), 1, 1, 1, 1, 0, 0, 0, 0, 1, w1, -1, fb::Activation::SWISH).Union(),
             {trunk}, {mid}, name + "_a");
    b.add_op(fb::OpParams::Conv2D, fb::CreateConv2D(b.fbb(), 1, 1, 1, 1, 0, 0, 0, 0, 1, w2, -1, fb::Activation::NONE).Union(),
             {mid}, {out}, name + "_b");
    outputs.push_back(out);
  }
  return b.finish({in}, outputs);
}

std::unique_ptr<Model> load(const std::vector<uint8_t>& file) {
  std::unique_ptr<Model> model;
  const Status st = Model::load_buffer(file.data(), file.size(), &model);
  REQUIRE_MESSAGE(st.ok(), st.to_string());
  return model;
}

OpSchedule schedule_all(const fb::Model& g, int threads) {
  return schedule_ops(g, std::vector<bool>(g.ops()->size(), true), threads);
}

// Every enabled op once; every op after each op that writes a tensor it reads: in an earlier step,
// or earlier in the same chain (never in another chain of the same step).
void check_order(const fb::Model& g, const OpSchedule& s, size_t enabled_ops) {
  std::vector<int> writer(g.tensors()->size(), -1);
  for (uint32_t i = 0; i < g.ops()->size(); ++i)
    for (int32_t t : *g.ops()->Get(i)->outputs()) writer[static_cast<size_t>(t)] = static_cast<int>(i);
  std::map<uint32_t, std::pair<size_t, size_t>> place;  // op -> (chain, position) within its step
  std::set<uint32_t> seen;
  for (size_t st = 0; st < s.steps.size(); ++st) {
    const OpStep& step = s.steps[st];
    REQUIRE(!step.ops.empty());
    CHECK((step.chain_count() > 0 || step.ops.size() == 1));
    CHECK((step.chain_count() == 0 || !step.split));
    for (size_t k = 0; k < std::max<size_t>(1, step.chain_count()); ++k) {
      const uint32_t begin = step.chain_count() ? step.chain_begin[k] : 0;
      const uint32_t end = step.chain_count() ? step.chain_begin[k + 1] : 1;
      for (uint32_t j = begin; j < end; ++j) place[step.ops[j]] = {k, j};
    }
    for (uint32_t op : step.ops) {
      CHECK(seen.insert(op).second);
      CHECK(s.step_of_op[op] == static_cast<int>(st));
      for (int32_t t : *g.ops()->Get(op)->inputs()) {
        const int w = writer[static_cast<size_t>(t)];
        if (w < 0) continue;
        INFO("op " << op << " reads op " << w);
        const int ws = s.step_of_op[static_cast<size_t>(w)];
        CHECK(ws <= static_cast<int>(st));
        if (ws != static_cast<int>(st)) continue;
        CHECK(place[static_cast<uint32_t>(w)].first == place[op].first);
        CHECK(place[static_cast<uint32_t>(w)].second < place[op].second);
      }
    }
  }
  CHECK(seen.size() == enabled_ops);
}

TEST_CASE("schedule: at 2 threads the independent branches run as chains, dealt in balanced shares") {
  auto rng = test::make_rng(0x5C4ED);
  const auto model = load(branches_graph(rng));
  const fb::Model& g = model->graph();
  const OpSchedule s = schedule_all(g, 2);
  check_order(g, s, g.ops()->size());
  REQUIRE(s.steps.size() == 2);
  CHECK(s.steps[0].ops == std::vector<uint32_t>{0});
  CHECK(s.steps[0].split == worth_parallel(*g.ops()->Get(0), g));
  const OpStep& tail = s.steps[1];
  REQUIRE(tail.chain_count() == kBranches);
  // pthreadpool's shares of 9 tasks on 2 threads: 5 and 4.
  uint64_t load[2] = {0, 0};
  size_t count[2] = {0, 0};
  for (size_t k = 0; k < tail.chain_count(); ++k) {
    REQUIRE(tail.chain_begin[k + 1] - tail.chain_begin[k] == 2);
    const std::string a = g.ops()->Get(tail.ops[tail.chain_begin[k]])->name()->str();
    const std::string b = g.ops()->Get(tail.ops[tail.chain_begin[k] + 1])->name()->str();
    CHECK(a.substr(0, a.size() - 2) == b.substr(0, b.size() - 2));  // one branch: _a then _b
    CHECK(a.back() == 'a');
    const int t = tail.chain_thread[k];
    REQUIRE((t == 0 || t == 1));
    CHECK((k == 0 || tail.chain_thread[k - 1] <= t));  // thread 0's share first
    ++count[t];
    for (uint32_t j = tail.chain_begin[k]; j < tail.chain_begin[k + 1]; ++j) load[t] += op_cost(*g.ops()->Get(tail.ops[j]), g);
  }
  CHECK(count[0] == 5);
  CHECK(count[1] == 4);
  const uint64_t heavier = std::max(load[0], load[1]), lighter = std::min(load[0], load[1]);
  MESSAGE("thread loads " << load[0] << " and " << load[1]);
  CHECK(heavier - lighter <= heavier / 4);
}

TEST_CASE("schedule: one thread, too few chains for the threads, or a single chain keep graph order") {
  auto rng = test::make_rng(0xC4A1);
  const auto nine = load(branches_graph(rng));
  const auto one = load(branches_graph(rng, 1));
  struct Case {
    const Model* model;
    int threads;
  };
  // 9 chains: enough for 2 threads (4 each), not for 4 (16).
  for (const Case& c : {Case{nine.get(), 1}, Case{nine.get(), 4}, Case{one.get(), 2}}) {
    const fb::Model& g = c.model->graph();
    const OpSchedule s = schedule_all(g, c.threads);
    INFO(g.ops()->size() << " ops, " << c.threads << " threads");
    check_order(g, s, g.ops()->size());
    REQUIRE(s.steps.size() == g.ops()->size());
    for (uint32_t i = 0; i < g.ops()->size(); ++i) {
      CHECK(s.steps[i].ops == std::vector<uint32_t>{i});
      CHECK(s.steps[i].chain_count() == 0);
      CHECK(s.steps[i].split == worth_parallel(*g.ops()->Get(i), g));
    }
  }
}

TEST_CASE("schedule: ops that no requested output needs get no step") {
  auto rng = test::make_rng(0xD15A);
  const auto model = load(branches_graph(rng));
  ArenaPlanOptions two_threads;
  two_threads.threads = 2;
  const ArenaPlan plan = plan_arena(model->graph(), {model->find_output("branch3")}, two_threads);
  check_order(model->graph(), plan.schedule, 3);  // the trunk and branch 3's two convs
  for (uint32_t i = 0; i < model->graph().ops()->size(); ++i)
    CHECK((plan.schedule.step_of_op[i] >= 0) == static_cast<bool>(plan.op_enabled[i]));
}

TEST_CASE("schedule: chains side by side give the same bits at 1 and 2 threads, and match the reference") {
  auto rng = test::make_rng(0xB2A4);
  const std::vector<uint8_t> file = branches_graph(rng);
  const auto model = load(file);
  const std::vector<float> nhwc = test::random_floats(rng, kSide * kSide * kTrunk, -1.0f, 1.0f);
  std::map<std::string, test::ReferenceOutput> expected;
  const Status st = test::run_reference_nhwc(file, nhwc, &expected);
  REQUIRE_MESSAGE(st.ok(), st.to_string());

  std::vector<std::vector<float>> at_one_thread;
  for (int threads : {1, 2}) {
    const test::SessionRun run = test::run_fixed_threads(file, threads, Precision::kFp32, nhwc, /*frames=*/3);
    if (threads == 2 && run.threads < 2) MESSAGE("one core: the 2-thread session is capped at 1 thread, no chains");
    CHECK(run.chains == (run.threads == 2 ? static_cast<size_t>(kBranches) : 0u));
    CHECK(run.chained_ops == (run.threads == 2 ? static_cast<size_t>(2 * kBranches) : 0u));
    for (size_t o = 0; o < run.outputs.size(); ++o) {
      const std::vector<float>& got = run.outputs[o];
      const std::vector<float>& want = expected.at(run.names[o]).data;
      REQUIRE(want.size() == got.size());
      float worst = 0;
      for (int y = 0; y < kSide; ++y)
        for (int x = 0; x < kSide; ++x)
          for (int c = 0; c < kBranch; ++c)
            worst = std::max(worst, std::fabs(got[static_cast<size_t>((y * kSide + x) * kBranch + c)] -
                                              want[static_cast<size_t>((c * kSide + y) * kSide + x)]));
      INFO("threads " << run.threads << " output " << run.names[o]);
      CHECK(worst <= 1e-4f);
      if (threads == 1) at_one_thread.push_back(got);
      CHECK(at_one_thread[o] == got);
    }
  }
}

}  // namespace
}  // namespace egp

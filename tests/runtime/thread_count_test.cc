// Thread counts: the default is one thread per available core, and asking for more threads than
// cores never costs more than 1.5x the time at the core count (spinning pool workers without a
// core of their own used to stall every op: 3 threads on 2 cores were 100x slower).
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "runtime/core_count.h"
#include "runtime/session.h"
#include "tests/support/egp_builder.h"

namespace egp {
namespace {

// input [1,32,32,64] -> 12 x (3x3 conv 64->64, swish): ~10 ms, in enough ops that a stall per op shows.
std::vector<uint8_t> conv_stack_graph() {
  test::EgpBuilder b;
  int x = b.add_tensor("input", {1, 32, 32, 64});
  const int w = b.add_buffer(std::vector<float>(64 * 3 * 3 * 64, 0.01f));
  for (int i = 0; i < 12; ++i) {
    const int y = b.add_tensor("conv" + std::to_string(i), {1, 32, 32, 64});
    b.add_op(fb::OpParams::Conv2D, fb::CreateConv2D(b.fbb(), 3, 3, 1, 1, 1, 1, 1, 1, 1, w, -1, fb::Activation::SWISH).Union(),
             {x}, {y}, "conv" + std::to_string(i));
    x = y;
  }
  return b.finish({0}, {x});
}

// The fastest of `runs` inferences, in ms: the minimum is what the configuration can do, the
// rest is other load on the machine.
double fastest_run_ms(const Model& model, int threads, int runs) {
  SessionOptions options;
  options.threads = threads;
  std::unique_ptr<Session> session;
  REQUIRE(Session::create(model, options, &session).ok());
  double best = 1e30;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    REQUIRE(session->run().ok());
    best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

TEST_CASE("threads: 0 means one per available core, and requests above the core count are capped") {
  const int cores = available_cores();
  REQUIRE(cores >= 1);
  CHECK(effective_threads(0) == cores);
  CHECK(effective_threads(1) == 1);
  CHECK(effective_threads(cores) == cores);
  CHECK(effective_threads(cores + 1) == cores);
  CHECK(effective_threads(kMaxSessionThreads) == cores);
  const std::vector<uint8_t> file = conv_stack_graph();
  std::unique_ptr<Model> model;
  REQUIRE(Model::load_buffer(file.data(), file.size(), &model).ok());
  for (int requested : {0, 1, cores + 1, kMaxSessionThreads}) {
    SessionOptions options;
    options.threads = requested;
    std::unique_ptr<Session> session;
    REQUIRE(Session::create(*model, options, &session).ok());
    CHECK(session->threads() == effective_threads(requested));
  }
}

TEST_CASE("threads: more threads than cores cost at most 1.5x the time at the core count") {
  const int cores = available_cores();
  const std::vector<uint8_t> file = conv_stack_graph();
  std::unique_ptr<Model> model;
  REQUIRE(Model::load_buffer(file.data(), file.size(), &model).ok());
  const double at_cores = fastest_run_ms(*model, cores, 15);
  for (int threads : {cores + 1, 3 * cores, kMaxSessionThreads}) {
    const double t = fastest_run_ms(*model, threads, 15);
    MESSAGE(threads << " threads on " << cores << " cores: " << t << " ms, " << cores << " threads: " << at_cores << " ms");
    CHECK(t <= 1.5 * at_cores);
  }
}

}  // namespace
}  // namespace egp

// Session::run never allocates: every C++ allocation and every XNNPACK allocation is counted
// while a prepared session runs frame after frame, at 1 and 2 threads.
#include <doctest/doctest.h>

#include "runtime/session.h"
#include "runtime/xnnpack_setup.h"
#include "tests/support/counting_allocator.h"
#include "tests/support/tiny_graphs.h"

namespace egp {
namespace {

void check_no_allocation(const std::vector<uint8_t>& file, int threads) {
  std::unique_ptr<Model> model;
  Status st = Model::load_buffer(file.data(), file.size(), &model);
  REQUIRE_MESSAGE(st.ok(), st.to_string());
  SessionOptions options;
  options.threads = threads;
  std::unique_ptr<Session> session;
  st = Session::create(*model, options, &session);
  REQUIRE_MESSAGE(st.ok(), st.to_string());
  for (size_t i = 0; i < session->input().elements; ++i) session->input().data[i] = 0.01f * static_cast<float>(i % 97) - 0.4f;
  REQUIRE(session->run().ok());  // the first run may touch lazily mapped pages, never the heap
  const uint64_t news = test::allocation_count();
  const uint64_t xnn = xnnpack_memory_stats().allocations;
  for (int i = 0; i < 5; ++i) REQUIRE(session->run().ok());
  CHECK(test::allocation_count() - news == 0);
  CHECK(xnnpack_memory_stats().allocations - xnn == 0);
}

TEST_CASE("run() allocates nothing, at 1 and 2 threads") {
  for (int threads : {1, 2}) {
    INFO("threads " << threads);
    check_no_allocation(test::conv_swish_pool_graph(), threads);
    check_no_allocation(test::se_block_graph(), threads);
    check_no_allocation(test::fusion_graph(), threads);
    check_no_allocation(test::depthwise_multiplier_graph(), threads);
  }
}

TEST_CASE("the allocation counter counts") {
  const uint64_t before = test::allocation_count();
  // A direct call: new-expressions may legally be elided, operator new calls may not.
  void* p = ::operator new(16);
  ::operator delete(p);
  CHECK(test::allocation_count() - before == 1);
}

}  // namespace
}  // namespace egp

// libFuzzer target for the loader: any bytes either load (and then prepare and run without
// crashing) or are rejected with a Status. Built in the sanitizer flavour with clang.
#include <cstddef>
#include <cstdint>

#include "runtime/arena_plan.h"
#include "runtime/model.h"
#include "runtime/session.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::unique_ptr<egp::Model> model;
  if (!egp::Model::load_buffer(data, size, &model).ok()) return 0;
  // Valid but huge graphs are legal; only run the ones small enough for a fuzzing loop.
  if (egp::plan_arena(model->graph(), {}).arena_bytes > (64u << 20)) return 0;
  std::unique_ptr<egp::Session> session;
  if (!egp::Session::create(*model, egp::SessionOptions(), &session).ok()) return 0;
  (void)session->run();
  return 0;
}

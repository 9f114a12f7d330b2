// libFuzzer target for the loader: any bytes either load or are rejected with a Status. What
// loads must then do what the pose engine does with it: look its outputs up by name, prepare
// (one gate: Session::create may fail only for lack of memory, never for what the loader let
// through) and run, without crashing. Built in the sanitizer flavour with clang.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "runtime/arena_plan.h"
#include "runtime/model.h"
#include "runtime/session.h"

namespace {

// The names PoseEngine::create looks up (platform/engine/pose_engine.cc), plus one no file has.
constexpr const char* kLookedUpNames[] = {"regression", "classification", "rotation", "translation_raw", "hand", ""};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::unique_ptr<egp::Model> model;
  if (!egp::Model::load_buffer(data, size, &model).ok()) return 0;
  for (const char* name : kLookedUpNames) (void)model->find_output(name);
  // Valid but huge graphs are legal; only prepare the ones small enough for a fuzzing loop.
  if (egp::plan_arena(model->graph(), {}).arena_bytes > (64u << 20)) return 0;
  std::unique_ptr<egp::Session> session;
  const egp::Status st = egp::Session::create(*model, egp::SessionOptions(), &session);
  if (st.code() == egp::StatusCode::kOutOfMemory) return 0;
  if (!st.ok()) {
    std::fprintf(stderr, "the loader accepted a model Session::create rejects: %s\n", st.to_string().c_str());
    std::abort();
  }
  for (const char* name : kLookedUpNames) (void)session->find_output(name);
  (void)session->run();
  return 0;
}

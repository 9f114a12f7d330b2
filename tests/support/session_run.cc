#include "tests/support/session_run.h"

#include <doctest/doctest.h>

#include <memory>

#include "runtime/session.h"

namespace egp::test {

SessionRun run_fixed_threads(const std::vector<uint8_t>& file, int threads, Precision precision,
                             const std::vector<float>& input, int frames) {
  std::unique_ptr<Model> model;
  Status st = Model::load_buffer(file.data(), file.size(), &model);
  REQUIRE_MESSAGE(st.ok(), st.to_string());
  SessionOptions options;
  options.threads = threads;
  options.adapt_threads = false;
  options.precision = precision;
  std::unique_ptr<Session> session;
  st = Session::create(*model, options, &session);
  REQUIRE_MESSAGE(st.ok(), st.to_string());
  for (int i = 0; i < frames; ++i) {
    st = session->run(input.data(), input.size());
    REQUIRE_MESSAGE(st.ok(), st.to_string());
  }
  const TensorView& out = session->output(0);
  return {std::vector<float>(out.data, out.data + out.elements), session->threads(), session->parallel_regions_per_frame()};
}

}  // namespace egp::test

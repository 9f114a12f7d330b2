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
  SessionRun r;
  for (size_t o = 0; o < session->output_count(); ++o) {
    const TensorView& out = session->output(o);
    r.outputs.emplace_back(out.data, out.data + out.elements);
    r.names.push_back(out.name);
  }
  r.output = r.outputs.at(0);
  r.threads = session->threads();
  r.regions = session->parallel_regions_per_frame();
  r.chains = session->chains();
  r.chained_ops = session->chained_ops();
  return r;
}

}  // namespace egp::test

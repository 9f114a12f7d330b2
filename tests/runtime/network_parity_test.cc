// The whole network: every converted export, run by the runtime at 1 and 2 threads, matches the
// PyTorch outputs of the same seeded model: max|err| <= 1e-4 * max(1, max|ref|) per output.
// fp16 files (convert --precision fp16) and fp16 sessions are held to a bound relative to the
// output's own scale instead: EGP_PARITY_TOLERANCE=t means max|err| <= t * max|ref|, and
// EGP_PARITY_PRECISION=auto|fp32|fp16 is the session precision (default auto).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "apps/egopose/npy_file.h"
#include "apps/egopose/tensor_layout.h"
#include "runtime/session.h"

namespace egp {
namespace {

namespace fs = std::filesystem;

// Every variant tools/export_test_models.py writes: opsets 9..17 at 256, BN kept at 11 and 17,
// and 384 at opsets 9 and 13.
constexpr int kExpectedVariants = 13;

std::string env_or_empty(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

struct Comparison {
  double max_err = 0, max_ref = 0, limit = 0;
};

// 0 = the fp32 bound; else the relative tolerance of EGP_PARITY_TOLERANCE.
double relative_tolerance() {
  const std::string t = env_or_empty("EGP_PARITY_TOLERANCE");
  return t.empty() ? 0.0 : std::atof(t.c_str());
}

Comparison compare(const TensorView& out, const NpyArray& ref) {
  std::vector<float> got(out.data, out.data + out.elements);
  if (out.shape.size() == 4 && out.onnx_shape.size() == 4 && out.onnx_shape[1] == out.shape[3]) {
    nhwc_to_nchw(out.data, static_cast<size_t>(out.shape[1]), static_cast<size_t>(out.shape[2]),
                 static_cast<size_t>(out.shape[3]), got.data());
  }
  Comparison c;
  double max_ref = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    max_ref = std::max(max_ref, std::fabs(static_cast<double>(ref.data[i])));
    const double e = std::fabs(static_cast<double>(got[i]) - ref.data[i]);
    c.max_err = std::isnan(e) ? INFINITY : std::max(c.max_err, e);
  }
  c.max_ref = max_ref;
  const double relative = relative_tolerance();
  c.limit = relative > 0 ? relative * max_ref : 1e-4 * std::max(1.0, max_ref);
  return c;
}

void check_variant(const fs::path& egp, const fs::path& models_dir) {
  const std::string base = egp.stem().string();
  std::unique_ptr<Model> model;
  Status st = Model::load_file(egp.string(), &model);
  REQUIRE_MESSAGE(st.ok(), st.to_string());
  NpyArray input;
  std::map<std::string, NpyArray> ref;
  st = read_npy((models_dir / (base + ".input.npy")).string(), &input);
  REQUIRE_MESSAGE(st.ok(), st.to_string());
  st = read_npz((models_dir / (base + ".reference.npz")).string(), &ref);
  REQUIRE_MESSAGE(st.ok(), st.to_string());
  Precision precision = Precision::kAuto;
  const std::string precision_env = env_or_empty("EGP_PARITY_PRECISION");
  REQUIRE_MESSAGE((precision_env.empty() || parse_precision(precision_env, &precision)),
                  "EGP_PARITY_PRECISION must be auto, fp32 or fp16, got " << precision_env);
  for (int threads : {1, 2}) {
    SessionOptions options;
    options.threads = threads;
    options.precision = precision;
    std::unique_ptr<Session> session;
    st = Session::create(*model, options, &session);
    REQUIRE_MESSAGE(st.ok(), st.to_string());
    const TensorView& in = session->input();
    REQUIRE(input.data.size() == in.elements);
    nchw_to_nhwc(input.data.data(), static_cast<size_t>(in.shape[3]), static_cast<size_t>(in.shape[1]),
                 static_cast<size_t>(in.shape[2]), in.data);
    st = session->run();
    REQUIRE_MESSAGE(st.ok(), st.to_string());
    REQUIRE(session->output_count() == 10);
    for (size_t i = 0; i < session->output_count(); ++i) {
      const TensorView& out = session->output(i);
      auto it = ref.find(out.name);
      REQUIRE_MESSAGE(it != ref.end(), "reference lacks output " << out.name);
      REQUIRE(it->second.shape == out.onnx_shape);
      const Comparison c = compare(out, it->second);
      MESSAGE(base << " threads " << threads << " " << std::string(precision_name(session->precision())) << " " << out.name
                   << ": max|err| " << c.max_err << " = " << c.max_err / std::max(c.max_ref, 1e-30) << " of max|ref| "
                   << c.max_ref << " (limit " << c.limit << ")");
      CHECK_MESSAGE(c.max_err <= c.limit, base << " threads " << threads << " output " << out.name << ": max|err| "
                                               << c.max_err << " exceeds " << c.limit);
    }
  }
}

TEST_CASE("every converted export matches the PyTorch reference at 1 and 2 threads") {
  const std::string models = env_or_empty("EGP_MODELS_DIR"), converted = env_or_empty("EGP_CONVERTED_DIR");
  const bool configured = !models.empty() && !converted.empty();
  REQUIRE_MESSAGE(configured, "EGP_MODELS_DIR / EGP_CONVERTED_DIR are not set (run through ctest)");
  int found = 0;
  for (const auto& entry : fs::directory_iterator(converted)) {
    if (entry.path().extension() != ".egp") continue;
    ++found;
    SUBCASE(entry.path().stem().string().c_str()) { check_variant(entry.path(), models); }
  }
  // The corpus of equivalent exports says its own size.
  const std::string expected_env = env_or_empty("EGP_EXPECTED_VARIANTS");
  const int expected = expected_env.empty() ? kExpectedVariants : std::atoi(expected_env.c_str());
  CHECK_MESSAGE(found >= expected, "only " << found << " converted models in " << converted
                                                    << "; run tools/export_test_models.py and the convert_test_models test");
}

}  // namespace
}  // namespace egp

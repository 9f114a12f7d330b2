#include "tests/converter/converter_test_util.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "apps/egopose/npy_file.h"
#include "converter/onnx/onnx_importer.h"
#include "converter/passes/passes.h"
#include "tests/support/egp_reference_executor.h"

namespace egp::test {

std::string pass_model(const std::string& name) {
  const std::string path = std::string(EGP_PASS_MODELS_DIR) + "/" + name + ".onnx";
  INFO("pass model ", path, " (written by tests/converter/make_pass_models.py at build time)");
  CHECK(std::filesystem::exists(path));
  return path;
}

std::string network_model(const std::string& base) {
  const char* dir = std::getenv("EGP_MODELS_DIR");
  const std::string path = std::string(dir ? dir : "") + "/" + base + ".onnx";
  if (!dir || !std::filesystem::exists(path)) {
    FAIL_CHECK("missing ", base, ".onnx in EGP_MODELS_DIR='", std::string(dir ? dir : "(unset)"),
               "': run /usr/bin/python3 tools/export_test_models.py --out-dir <models dir>");
    return "";
  }
  return path;
}

Status load_graph(const std::string& path, const std::string& stop_after, convert::Graph* graph) {
  convert::ImportInfo info;
  EGP_RETURN_IF_ERROR(convert::import_onnx_file(path, convert::ImportOptions(), graph, &info));
  if (stop_after.empty()) return Status::ok_status();
  return convert::run_pipeline(*graph, convert::default_pipeline(), stop_after == "all" ? "" : stop_after);
}

void for_both_opsets(const std::string& base, const std::string& stop_after,
                     const std::function<void(convert::Graph& graph)>& check) {
  for (const char* opset : {"_op9", "_op13"}) {
    const std::string name = base + opset;
    CAPTURE(name);
    convert::Graph graph;
    REQUIRE(load_graph(pass_model(name), stop_after, &graph).ok());
    check(graph);
  }
}

int count_ops(const convert::Graph& graph, const std::string& qualified_type) {
  int n = 0;
  for (int i = 0; i < graph.node_count(); ++i) {
    if (!graph.node(i).dead && graph.node(i).qualified_type() == qualified_type) ++n;
  }
  return n;
}

int count_onnx(const convert::Graph& graph, const std::vector<std::string>& types) {
  int n = 0;
  for (int i = 0; i < graph.node_count(); ++i) {
    const convert::Node& node = graph.node(i);
    if (!node.dead && node.domain == convert::Domain::kOnnx &&
        std::find(types.begin(), types.end(), node.op_type) != types.end()) {
      ++n;
    }
  }
  return n;
}

Status check_parity(const std::vector<uint8_t>& egp_file, const std::string& base_path,
                    std::vector<ParityResult>* results) {
  NpyArray input;
  EGP_RETURN_IF_ERROR(read_npy(base_path + ".input.npy", &input));
  std::map<std::string, NpyArray> reference;
  EGP_RETURN_IF_ERROR(read_npz(base_path + ".reference.npz", &reference));
  ReferenceExecutor executor;
  EGP_RETURN_IF_ERROR(executor.load_bytes(egp_file));
  std::map<std::string, ReferenceOutput> outputs;
  EGP_RETURN_IF_ERROR(executor.run(input.data, &outputs));
  results->clear();
  for (const auto& [name, ref] : reference) {
    auto it = outputs.find(name);
    if (it == outputs.end()) return invalid_model("the converted graph has no output '" + name + "'");
    if (it->second.shape != ref.shape || it->second.data.size() != ref.data.size()) {
      return invalid_model("output '" + name + "' has a different shape than the reference");
    }
    ParityResult r;
    r.output = name;
    double max_ref = 0;
    for (size_t i = 0; i < ref.data.size(); ++i) {
      max_ref = std::max(max_ref, std::fabs(static_cast<double>(ref.data[i])));
      const double err = std::fabs(static_cast<double>(it->second.data[i]) - ref.data[i]);
      r.max_err = std::isnan(err) ? INFINITY : std::max(r.max_err, err);
    }
    r.limit = 1e-4 * std::max(1.0, max_ref);
    results->push_back(r);
  }
  return Status::ok_status();
}

}  // namespace egp::test

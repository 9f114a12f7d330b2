// Shared helpers of the converter tests: where the test models are, loading a model through a
// prefix of the pipeline, op counting, and comparing a converted graph with PyTorch.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "base/status.h"
#include "converter/ir/graph.h"

namespace egp::test {

// The tiny pass models (make_pass_models.py output, generated at build time).
std::string pass_model(const std::string& name);

// BASE.onnx of a full-network export in $EGP_MODELS_DIR, or "" after a failed CHECK that tells
// the reader to run tools/export_test_models.py.
std::string network_model(const std::string& base);

// Imports `path` and runs the default pipeline up to and including `stop_after` ("" = import
// only, "all" = every pass).
Status load_graph(const std::string& path, const std::string& stop_after, convert::Graph* graph);

// Runs `check` on BASE_op9 and BASE_op13 (each pass model is exported at both opsets), each
// loaded through load_graph(..., stop_after, ...).
void for_both_opsets(const std::string& base, const std::string& stop_after,
                     const std::function<void(convert::Graph& graph)>& check);

// Live nodes of a qualified type ("Conv" for ONNX, "egp.Conv2D" for egp).
int count_ops(const convert::Graph& graph, const std::string& qualified_type);
// Number of live ONNX nodes whose type is in `types`.
int count_onnx(const convert::Graph& graph, const std::vector<std::string>& types);

struct ParityResult {
  std::string output;
  double max_err = 0;
  double limit = 0;
};

// Runs the .egp bytes with the reference executor on BASE.input.npy and compares every output
// with BASE.reference.npz: passes when max|err| <= 1e-4 * max(1, max|ref|) per output.
Status check_parity(const std::vector<uint8_t>& egp_file, const std::string& base_path,
                    std::vector<ParityResult>* results);

}  // namespace egp::test

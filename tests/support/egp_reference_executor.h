// A plain, slow, obviously-correct executor of .egp files for tests: naive loops over NHWC
// tensors, double accumulation, no planning and no XNNPACK. It checks converted graphs against the
// PyTorch reference independently of the optimized runtime, so it reads the file with nothing but
// the generated flatbuffers code and file_header.h (and runs the flatbuffers verifier).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "base/status.h"
#include "runtime/format/egp_generated.h"

namespace egp::test {

struct ReferenceOutput {
  std::vector<int64_t> shape;  // the ONNX shape (NCHW for image outputs, [1,N,K] for flat ones)
  std::vector<float> data;     // in that layout
};

class ReferenceExecutor {
 public:
  // Reads and validates a whole .egp file: header, verifier, tensor/buffer/op consistency.
  Status load_file(const std::string& path);
  Status load_bytes(std::vector<uint8_t> bytes);

  const fb::Model& model() const { return *model_; }
  // The graph input's ONNX shape, e.g. [1,3,256,256].
  std::vector<int64_t> input_onnx_shape() const;

  // Runs the graph on an input given in its ONNX layout (NCHW), or with `input_nhwc` in the
  // runtime's (as a session takes it), and returns every graph output, keyed by name, converted
  // back to its ONNX layout.
  Status run(const std::vector<float>& input, std::map<std::string, ReferenceOutput>* outputs, bool input_nhwc = false);

 private:
  Status validate();
  Status run_op(int index);
  float* tensor_data(int t);
  int64_t numel(int t) const;
  const float* buffer(int index) const;

  std::vector<uint8_t> bytes_;
  const fb::Model* model_ = nullptr;
  const uint8_t* weights_ = nullptr;
  uint64_t weights_size_ = 0;
  std::vector<std::vector<float>> storage_;  // per tensor; empty for views
};

// Loads `file` and runs it on an input in the runtime's layout (NHWC), as a session would.
Status run_reference_nhwc(const std::vector<uint8_t>& file, const std::vector<float>& input,
                          std::map<std::string, ReferenceOutput>* outputs);

}  // namespace egp::test

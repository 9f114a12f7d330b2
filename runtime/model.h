// Model: a loaded, fully checked .egp file (phase 1 of 3: load checks everything).
//
// After Model::load succeeds, every index, offset, size, shape and op parameter in the graph has
// been verified, so prepare and run can use them without re-checking. A Model is immutable and
// may be shared by several Sessions (on any threads).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "base/status.h"
#include "runtime/format/egp_generated.h"
#include "runtime/mapped_file.h"

namespace egp {

class Model {
 public:
  static Status load_file(const std::string& path, std::unique_ptr<Model>* out);
  // Copies the bytes; the caller's buffer may be freed afterwards.
  static Status load_buffer(const void* data, size_t size, std::unique_ptr<Model>* out);

  const fb::Model& graph() const { return *graph_; }
  const fb::Tensor& tensor(int index) const { return *graph_->tensors()->Get(static_cast<uint32_t>(index)); }
  fb::DataType buffer_dtype(int buffer_index) const;
  // The values of a FLOAT32 buffer (nullptr for a FLOAT16 one).
  const float* buffer_floats(int buffer_index) const;
  // The little-endian halves of a FLOAT16 buffer (base/half_float.h), 2-byte aligned.
  const uint8_t* buffer_data(int buffer_index) const;
  size_t buffer_bytes(int buffer_index) const;
  size_t buffer_elements(int buffer_index) const;
  // True when any weight buffer is FLOAT16 (`egopose convert --precision fp16`).
  bool has_half_weights() const { return has_half_weights_; }
  size_t weights_bytes() const { return weights_size_; }
  // Maps a weight buffer's pages in one go before it is packed.
  void prefetch_buffer(int buffer_index) const;
  // Drops the pages of a weight buffer once XNNPACK has packed its own copy.
  void release_buffer(int buffer_index) const;
  // Index of the graph input/output with this name, or -1.
  int find_output(const std::string& name) const;

 private:
  Model() = default;
  static Status from_file(std::unique_ptr<MappedFile> file, const std::string& where, std::unique_ptr<Model>* out);

  std::unique_ptr<MappedFile> file_;
  const fb::Model* graph_ = nullptr;
  size_t weights_offset_ = 0;
  size_t weights_size_ = 0;
  bool has_half_weights_ = false;
};

// Semantic checks after the flatbuffers verifier (model_checks.cc). `where` prefixes messages.
Status check_model_graph(const fb::Model& graph, const uint8_t* weights, size_t weights_size, const std::string& where);

}  // namespace egp

// Hand-built converter graphs, for the op types, attributes and shapes the torch exports of
// make_pass_models.py do not cover.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "converter/ir/graph.h"

namespace egp::test {

struct GraphBuilder {
  convert::Graph g;

  explicit GraphBuilder(int64_t opset) { g.opset = opset; }

  // A graph input of a known shape.
  convert::ValueId input(const std::string& name, convert::Shape shape);
  convert::ValueId floats(const std::string& name, convert::Shape dims, std::vector<float> values);
  convert::ValueId ints(const std::string& name, convert::Shape dims, std::vector<int64_t> values);
  // Appends an ONNX node "/OUTPUT" of `type` writing a new value OUTPUT. The reference is good
  // until the next node is added.
  convert::Node& node(const std::string& type, std::vector<convert::ValueId> inputs, const std::string& output);
  // node() with int-list and int attributes, for a one-line step; returns its output.
  convert::ValueId op(const std::string& type, std::vector<convert::ValueId> inputs, const std::string& output,
                      const std::map<std::string, std::vector<int64_t>>& ints_attrs = {},
                      const std::map<std::string, int64_t>& int_attrs = {});
  static convert::ValueId out(const convert::Node& n) { return n.outputs[0]; }
};

}  // namespace egp::test

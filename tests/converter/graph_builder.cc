#include "tests/converter/graph_builder.h"

#include <utility>

namespace egp::test {

convert::ValueId GraphBuilder::input(const std::string& name, convert::Shape shape) {
  convert::Value v;
  v.name = name;
  v.shape = std::move(shape);
  v.has_shape = true;
  const convert::ValueId id = g.add_value(v);
  g.inputs.push_back(id);
  return id;
}

convert::ValueId GraphBuilder::floats(const std::string& name, convert::Shape dims, std::vector<float> values) {
  return g.add_constant(name, convert::TensorData::from_floats(std::move(dims), std::move(values)));
}

convert::ValueId GraphBuilder::ints(const std::string& name, convert::Shape dims, std::vector<int64_t> values) {
  return g.add_constant(name, convert::TensorData::from_ints(std::move(dims), std::move(values)));
}

convert::Node& GraphBuilder::node(const std::string& type, std::vector<convert::ValueId> inputs, const std::string& output) {
  convert::Node n;
  n.name = "/" + output;
  n.op_type = type;
  n.inputs = std::move(inputs);
  convert::Value v;
  v.name = output;
  n.outputs = {g.add_value(v)};
  return g.mutable_node(g.add_node(std::move(n)));
}

convert::ValueId GraphBuilder::op(const std::string& type, std::vector<convert::ValueId> inputs, const std::string& output,
                                  const std::map<std::string, std::vector<int64_t>>& ints_attrs,
                                  const std::map<std::string, int64_t>& int_attrs) {
  convert::Node& n = node(type, std::move(inputs), output);
  for (const auto& [key, values] : ints_attrs) n.set_ints(key, values);
  for (const auto& [key, value] : int_attrs) n.set_int(key, value);
  return out(n);
}

}  // namespace egp::test

// BiFPN fast normalized fusion. After constant folding the export reads
//   Swish(Add(Add(Mul(c0, t0), Mul(c1, t1)), Mul(c2, t2)))
// where the c_i are the folded relu(w_i) / (sum relu(w) + 1e-4) scalars. The chain becomes one
// WeightedSum; a t_i made by a single-use 2x Upsample or zero-padded SAME 3x3/2 MaxPool is taken
// from before that op (transform UPSAMPLE2X / MAXPOOL3X3S2), so the resampled tensor is never
// materialised.
#include <algorithm>
#include <vector>

#include "converter/passes/passes.h"
#include "converter/passes/pattern_utils.h"

namespace egp::convert {
namespace {

struct Term {
  float weight;
  ValueId input;
  FuseInput transform;
  int mul;       // the Mul node
  int absorbed;  // the Upsample/MaxPool node taken in, or -1
};

// Collects c_i * t_i terms under `value`, left to right. Every Add/Mul in the chain must feed
// only the chain.
bool collect_terms(const Graph& graph, ValueId value, int consumer, std::vector<Term>* terms, std::vector<int>* adds) {
  const int p = graph.producer(value);
  if (p < 0 || sole_consumer(graph, value) != consumer) return false;
  const Node& node = graph.node(p);
  if (node.is_onnx("Add") && node.inputs.size() == 2) {
    adds->push_back(p);
    return collect_terms(graph, node.inputs[0], p, terms, adds) && collect_terms(graph, node.inputs[1], p, terms, adds);
  }
  if (node.is_onnx("Mul") && node.inputs.size() == 2) {
    float c;
    for (int k = 0; k < 2; ++k) {
      if (scalar_constant(graph, node.inputs[k], &c) && !graph.value(node.inputs[1 - k]).is_constant()) {
        terms->push_back({c, node.inputs[1 - k], FuseInput::kIdentity, p, -1});
        return true;
      }
    }
  }
  return false;
}

bool is_same_pool3x3s2(const Graph& graph, const Node& pool) {
  if (pool.attr_int("pad_value", 0) != static_cast<int64_t>(PadValue::kZero)) return false;
  if (pool.attr_ints("kernel") != std::vector<int64_t>{3, 3} || pool.attr_ints("strides") != std::vector<int64_t>{2, 2}) {
    return false;
  }
  const Shape& x = graph.value(pool.inputs[0]).shape;
  const auto ph = same_padding(x[2], 3, 2);
  const auto pw = same_padding(x[3], 3, 2);
  return pool.attr_ints("pads") == std::vector<int64_t>{ph[0], pw[0], ph[1], pw[1]};
}

// Looks through a single-use resampling producer of the term's input.
void absorb_resampling(const Graph& graph, Term* term) {
  const int p = graph.producer(term->input);
  if (p < 0 || sole_consumer(graph, term->input) != term->mul) return;
  const Node& node = graph.node(p);
  if (node.is_egp(egp_op::kUpsample) && node.attr_int("scale", 0) == 2) {
    term->transform = FuseInput::kUpsample2x;
  } else if (node.is_egp(egp_op::kMaxPool2D) && is_same_pool3x3s2(graph, node)) {
    term->transform = FuseInput::kMaxPool3x3s2;
  } else {
    return;
  }
  term->absorbed = p;
  term->input = node.inputs[0];
}

}  // namespace

Status fuse_weighted_sum(Graph& graph) {
  for (int s = 0; s < graph.node_count(); ++s) {
    const Node& swish = graph.node(s);
    if (swish.dead || !swish.is_egp(egp_op::kSwish)) continue;
    std::vector<Term> terms;
    std::vector<int> adds;
    if (!collect_terms(graph, swish.inputs[0], s, &terms, &adds) || adds.empty()) continue;
    // ONNX Add broadcasts; WeightedSum needs every term at the output's shape.
    const Shape& out_shape = graph.value(swish.outputs[0]).shape;
    bool same_shapes = true;
    for (const Term& t : terms) same_shapes &= graph.value(t.input).shape == out_shape;
    if (!same_shapes) continue;
    for (Term& t : terms) absorb_resampling(graph, &t);

    Node fused;
    fused.op_type = egp_op::kWeightedSum;
    fused.domain = Domain::kEgp;
    fused.outputs = swish.outputs;
    std::vector<float> weights;
    std::vector<int64_t> transforms;
    int first = s;
    for (const Term& t : terms) {
      fused.inputs.push_back(t.input);
      weights.push_back(t.weight);
      transforms.push_back(static_cast<int64_t>(t.transform));
      first = std::min({first, t.mul, t.absorbed < 0 ? first : t.absorbed});
    }
    for (int a : adds) first = std::min(first, a);
    fused.name = graph.node(first).name;
    fused.set_floats("weights", std::move(weights));
    fused.set_ints("transforms", std::move(transforms));
    fused.set_activation(Activation::kSwish);
    for (const Term& t : terms) {
      graph.kill_node(t.mul);
      if (t.absorbed >= 0) graph.kill_node(t.absorbed);
    }
    for (int a : adds) graph.kill_node(a);
    graph.mutable_node(s) = std::move(fused);
  }
  return Status::ok_status();
}

}  // namespace egp::convert

#include "runtime/arena_plan.h"

#include <algorithm>
#include <numeric>

#include "runtime/memory_planner.h"
#include "runtime/op_schedule.h"
#include "runtime/writer_aware_planner.h"

namespace egp {
namespace {

int64_t tensor_bytes(const fb::Tensor& t) {
  int64_t n = 4;
  for (int32_t d : *t.shape()) n *= d;
  return n;
}

// Union-find over storage: views share their base's bytes, in-place outputs their input's.
struct StorageGroups {
  std::vector<int> parent;
  explicit StorageGroups(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int root(int t) {
    while (parent[static_cast<size_t>(t)] != t) t = parent[static_cast<size_t>(t)] = parent[static_cast<size_t>(parent[static_cast<size_t>(t)])];
    return t;
  }
};

std::vector<bool> mark_enabled_ops(const fb::Model& g, const std::vector<int>& wanted_outputs) {
  const size_t n_tensors = g.tensors()->size();
  std::vector<bool> needed(n_tensors, false);
  auto need = [&](int32_t t) {
    needed[static_cast<size_t>(t)] = true;
    // A requested base tensor is written through its views.
    for (uint32_t v = 0; v < n_tensors; ++v)
      if (g.tensors()->Get(v)->view_of() == t) needed[v] = true;
  };
  if (wanted_outputs.empty()) {
    for (int32_t t : *g.outputs()) need(t);
  } else {
    for (int o : wanted_outputs) need(g.outputs()->Get(static_cast<uint32_t>(o)));
  }
  std::vector<bool> enabled(g.ops()->size(), false);
  for (uint32_t i = g.ops()->size(); i-- > 0;) {
    const fb::Op* op = g.ops()->Get(i);
    bool useful = false;
    for (int32_t t : *op->outputs()) useful = useful || needed[static_cast<size_t>(t)];
    if (!useful) continue;
    enabled[i] = true;
    for (int32_t t : *op->inputs()) need(t);  // an input assembled from views needs their producers
  }
  return enabled;
}

}  // namespace

bool op_allows_in_place(const fb::Op& op, const fb::Model& graph) {
  switch (op.params_type()) {
    case fb::OpParams::Add:
    case fb::OpParams::Sigmoid:
    case fb::OpParams::Swish:
      return true;
    case fb::OpParams::Mul: {  // only when the first input has the output's shape (always true) 
      const auto* a = graph.tensors()->Get(static_cast<uint32_t>(op.inputs()->Get(0)))->shape();
      const auto* o = graph.tensors()->Get(static_cast<uint32_t>(op.outputs()->Get(0)))->shape();
      return a->size() == o->size() && std::equal(a->begin(), a->end(), o->begin());
    }
    default:
      return false;
  }
}

ArenaPlan plan_arena(const fb::Model& g, const std::vector<int>& wanted_outputs, const ArenaPlanOptions& options) {
  const int threads = options.threads;
  ArenaPlan plan;
  plan.op_enabled = mark_enabled_ops(g, wanted_outputs);
  plan.schedule = schedule_ops(g, plan.op_enabled, threads);
  const size_t n_tensors = g.tensors()->size();
  const int n_ops = static_cast<int>(g.ops()->size());
  const int n_steps = static_cast<int>(plan.schedule.steps.size());
  constexpr int kUnused = -2;

  StorageGroups groups(n_tensors);
  std::vector<bool> pinned(n_tensors, false);  // graph I/O and view bases are never reused in place
  for (uint32_t t = 0; t < n_tensors; ++t) {
    const int32_t base = g.tensors()->Get(t)->view_of();
    if (base >= 0) {
      groups.parent[t] = base;
      pinned[static_cast<size_t>(base)] = pinned[t] = true;
    }
  }
  // Lifetimes per storage root, in steps of the schedule: [first write, last read]; what the ops
  // of a step of chains touch lives through the whole step. Inputs live from before the first
  // step, outputs until after the last (the caller reads them). The input also lives to the end:
  // run() runs on whatever input() holds, so a second run() must find the same input (bench
  // does that).
  std::vector<int> first(n_tensors, kUnused), last(n_tensors, kUnused);
  auto touch = [&](int32_t t, int at) {
    const size_t r = static_cast<size_t>(groups.root(t));
    first[r] = first[r] == kUnused ? at : std::min(first[r], at);
    last[r] = std::max(last[r], at);
  };
  for (int32_t t : *g.inputs()) {
    pinned[static_cast<size_t>(t)] = true;
    touch(t, -1);
  }
  for (int32_t t : *g.outputs()) pinned[static_cast<size_t>(t)] = true;

  for (int i = 0; i < n_ops; ++i) {
    if (!plan.op_enabled[static_cast<size_t>(i)]) continue;
    const fb::Op* op = g.ops()->Get(static_cast<uint32_t>(i));
    const int step = plan.schedule.step_of_op[static_cast<size_t>(i)];
    for (int32_t t : *op->inputs()) touch(t, step);
    for (int32_t t : *op->outputs()) touch(t, step);
  }
  // In place: an elementwise op may write over its first input when it is that input's last
  // reader, which is known only after the full scan above.
  std::vector<int> true_last = last;
  for (int32_t t : *g.inputs()) true_last[static_cast<size_t>(groups.root(t))] = n_steps;
  for (int32_t t : *g.outputs()) {
    const size_t r = static_cast<size_t>(groups.root(t));
    true_last[r] = n_steps;
  }
  for (int i = 0; i < n_ops; ++i) {
    if (!plan.op_enabled[static_cast<size_t>(i)]) continue;
    const fb::Op* op = g.ops()->Get(static_cast<uint32_t>(i));
    if (!op_allows_in_place(*op, g)) continue;
    // In a step of chains, another thread may still read the input.
    const int step = plan.schedule.step_of_op[static_cast<size_t>(i)];
    if (plan.schedule.steps[static_cast<size_t>(step)].chain_count() > 0) continue;
    const int32_t in = op->inputs()->Get(0), out = op->outputs()->Get(0);
    const size_t rin = static_cast<size_t>(groups.root(in)), rout = static_cast<size_t>(groups.root(out));
    if (pinned[static_cast<size_t>(in)] || pinned[static_cast<size_t>(out)] || pinned[rin] || rin == rout) continue;
    if (true_last[rin] != step) continue;  // someone reads the input after this op
    // The other operand must not live in the same bytes (a + a in place is fine, but keep it simple).
    bool shares = false;
    for (uint32_t k = 1; k < op->inputs()->size(); ++k) shares = shares || groups.root(op->inputs()->Get(k)) == static_cast<int>(rin);
    if (shares) continue;
    groups.parent[rout] = static_cast<int>(rin);
    first[rin] = std::min(first[rin], first[rout]);
    true_last[rin] = true_last[rout];
    ++plan.in_place_ops;
  }

  // Per op: its chain (-1 outside chains), its position in it, and the thread that writes its
  // outputs (a split op's threads write consecutive parts, a chain's ops its thread, any other op
  // the caller's thread).
  std::vector<int> chain_of_op(static_cast<size_t>(n_ops), -1), position(static_cast<size_t>(n_ops), 0);
  std::vector<int> writer(static_cast<size_t>(n_ops), 0);
  int chain_id = 0;
  for (const OpStep& step : plan.schedule.steps) {
    if (step.split) writer[step.ops[0]] = kEveryThread;
    for (size_t k = 0; k < step.chain_count(); ++k, ++chain_id)
      for (uint32_t j = step.chain_begin[k]; j < step.chain_begin[k + 1]; ++j) {
        chain_of_op[step.ops[j]] = chain_id;
        position[step.ops[j]] = static_cast<int>(j - step.chain_begin[k]);
        writer[step.ops[j]] = step.chain_thread[k];
      }
  }
  // Buffers that only the ops of one chain touch: that chain's, with their positions in it.
  constexpr int kUntouched = -2;
  std::vector<int> root_chain(n_tensors, kUntouched), chain_first(n_tensors, 0), chain_last(n_tensors, 0);
  for (int i = 0; i < n_ops; ++i) {
    if (!plan.op_enabled[static_cast<size_t>(i)]) continue;
    const fb::Op* op = g.ops()->Get(static_cast<uint32_t>(i));
    auto note = [&](int32_t t) {
      const size_t r = static_cast<size_t>(groups.root(t));
      const int c = pinned[r] || pinned[static_cast<size_t>(t)] ? -1 : chain_of_op[static_cast<size_t>(i)];
      const int at = position[static_cast<size_t>(i)];
      if (root_chain[r] == kUntouched) {
        root_chain[r] = c;
        chain_first[r] = chain_last[r] = at;
      } else if (root_chain[r] != c) {
        root_chain[r] = -1;
      } else {
        chain_first[r] = std::min(chain_first[r], at);
        chain_last[r] = std::max(chain_last[r], at);
      }
    };
    for (int32_t t : *op->inputs()) note(t);
    for (int32_t t : *op->outputs()) note(t);
  }

  // One request per storage root that anything touches.
  std::vector<BufferRequest> requests;
  std::vector<int> request_of(n_tensors, -1);
  std::vector<int64_t> root_bytes(n_tensors, 0);
  for (uint32_t t = 0; t < n_tensors; ++t) {
    const size_t r = static_cast<size_t>(groups.root(static_cast<int>(t)));
    root_bytes[r] = std::max(root_bytes[r], tensor_bytes(*g.tensors()->Get(t)));
  }
  for (uint32_t r = 0; r < n_tensors; ++r) {
    if (groups.root(static_cast<int>(r)) != static_cast<int>(r) || first[r] == kUnused) continue;
    request_of[r] = static_cast<int>(requests.size());
    BufferRequest q{static_cast<size_t>(root_bytes[r]) + kTensorSlackBytes, first[r], true_last[r]};
    if (root_chain[r] >= 0) {
      q.chain = root_chain[r];
      q.chain_first = chain_first[r];
      q.chain_last = chain_last[r];
    }
    requests.push_back(q);
  }
  MemoryPlan mp;
  if (threads < 2) {
    mp = plan_memory(requests, kArenaAlignment);
  } else {
    std::vector<BufferWrite> writes;
    for (int i = 0; i < n_ops; ++i) {
      if (!plan.op_enabled[static_cast<size_t>(i)]) continue;
      const fb::Op* op = g.ops()->Get(static_cast<uint32_t>(i));
      for (int32_t t : *op->outputs()) {
        const int req = request_of[static_cast<size_t>(groups.root(t))];
        if (req < 0) continue;
        const fb::Tensor* x = g.tensors()->Get(static_cast<uint32_t>(t));
        BufferWrite w;
        w.request = static_cast<size_t>(req);
        w.step = plan.schedule.step_of_op[static_cast<size_t>(i)];
        w.offset = x->view_of() >= 0 ? static_cast<size_t>(x->view_offset()) * options.element_bytes : 0;
        w.bytes = static_cast<size_t>(tensor_bytes(*x)) / 4 * options.element_bytes;
        w.thread = writer[static_cast<size_t>(i)];
        writes.push_back(w);
      }
    }
    mp = plan_memory_by_writer(requests, writes, threads, kArenaAlignment);
    if (options.count_cross_thread_writes) {
      plan.cross_thread_write_bytes = cross_thread_write_bytes(requests, writes, threads, mp);
      plan.cross_thread_write_bytes_by_size = cross_thread_write_bytes(requests, writes, threads, plan_memory(requests, kArenaAlignment));
    }
  }
  plan.arena_bytes = mp.arena_bytes;
  plan.tensor_offset.assign(n_tensors, -1);
  for (uint32_t t = 0; t < n_tensors; ++t) {
    const int r = groups.root(static_cast<int>(t));
    const int req = request_of[static_cast<size_t>(r)];
    if (req < 0) continue;
    const fb::Tensor* x = g.tensors()->Get(t);
    const int64_t view_bytes = x->view_of() >= 0 ? x->view_offset() * 4 : 0;
    plan.tensor_offset[t] = static_cast<int64_t>(mp.offsets[static_cast<size_t>(req)]) + view_bytes;
  }
  return plan;
}

}  // namespace egp

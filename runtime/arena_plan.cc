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

constexpr int kUnused = -2;

// Where each tensor's bytes are while the plan is made: storage roots (views share their
// base's bytes, in-place outputs their input's) and each root's lifetime in steps of the schedule.
struct Storage {
  StorageGroups groups;
  std::vector<bool> pinned;      // graph I/O and view bases are never reused in place
  std::vector<int> first, last;  // per root: [first write, last read], kUnused if nothing touches it
  explicit Storage(size_t n) : groups(n), pinned(n, false), first(n, kUnused), last(n, kUnused) {}
};

// Per op: its chain (-1 outside chains), its position in it, and the thread that writes its
// outputs (a split op's threads write consecutive parts, a chain's ops its thread, any other op
// the caller's thread).
struct OpThreads {
  std::vector<int> chain_of_op, position, writer;
};

// Buffers that only the ops of one chain touch: per root, that chain (-1 for any other buffer)
// and the positions in it of the first and last op touching it.
struct ChainBuffers {
  std::vector<int> root_chain, chain_first, chain_last;
};

// Views join their base's storage; both, and the graph's inputs and outputs, are pinned.
Storage group_views(const fb::Model& g) {
  const size_t n_tensors = g.tensors()->size();
  Storage st(n_tensors);
  for (uint32_t t = 0; t < n_tensors; ++t) {
    const int32_t base = g.tensors()->Get(t)->view_of();
    if (base >= 0) {
      st.groups.parent[t] = base;
      st.pinned[static_cast<size_t>(base)] = st.pinned[t] = true;
    }
  }
  for (int32_t t : *g.inputs()) st.pinned[static_cast<size_t>(t)] = true;
  for (int32_t t : *g.outputs()) st.pinned[static_cast<size_t>(t)] = true;
  return st;
}

// Lifetimes per storage root, in steps of the schedule: [first write, last read]; what the ops
// of a step of chains touch lives through the whole step. Inputs live from before the first
// step, outputs until after the last (the caller reads them). The input also lives to the end:
// run() runs on whatever input() holds, so a second run() must find the same input (bench
// does that).
void measure_lifetimes(const fb::Model& g, const ArenaPlan& plan, Storage* st) {
  auto touch = [&](int32_t t, int at) {
    const size_t r = static_cast<size_t>(st->groups.root(t));
    st->first[r] = st->first[r] == kUnused ? at : std::min(st->first[r], at);
    st->last[r] = std::max(st->last[r], at);
  };
  for (int32_t t : *g.inputs()) touch(t, -1);
  for (uint32_t i = 0; i < g.ops()->size(); ++i) {
    if (!plan.op_enabled[i]) continue;
    const fb::Op* op = g.ops()->Get(i);
    const int step = plan.schedule.step_of_op[i];
    for (int32_t t : *op->inputs()) touch(t, step);
    for (int32_t t : *op->outputs()) touch(t, step);
  }
  const int n_steps = static_cast<int>(plan.schedule.steps.size());
  for (int32_t t : *g.inputs()) st->last[static_cast<size_t>(st->groups.root(t))] = n_steps;
  for (int32_t t : *g.outputs()) st->last[static_cast<size_t>(st->groups.root(t))] = n_steps;
}

// In place: an elementwise op may write over its first input when it is that input's last
// reader, which is known only once every lifetime is. Returns how many ops do.
size_t share_in_place(const fb::Model& g, const ArenaPlan& plan, Storage* st) {
  size_t shared = 0;
  for (uint32_t i = 0; i < g.ops()->size(); ++i) {
    if (!plan.op_enabled[i]) continue;
    const fb::Op* op = g.ops()->Get(i);
    if (!op_allows_in_place(*op, g)) continue;
    // In a step of chains, another thread may still read the input.
    const int step = plan.schedule.step_of_op[i];
    if (plan.schedule.steps[static_cast<size_t>(step)].chain_count() > 0) continue;
    const int32_t in = op->inputs()->Get(0), out = op->outputs()->Get(0);
    const size_t rin = static_cast<size_t>(st->groups.root(in)), rout = static_cast<size_t>(st->groups.root(out));
    if (st->pinned[static_cast<size_t>(in)] || st->pinned[static_cast<size_t>(out)] || st->pinned[rin] || rin == rout) continue;
    if (st->last[rin] != step) continue;  // someone reads the input after this op
    // The other operand must not live in the same bytes (a + a in place is fine, but keep it simple).
    bool shares = false;
    for (uint32_t k = 1; k < op->inputs()->size(); ++k) shares = shares || st->groups.root(op->inputs()->Get(k)) == static_cast<int>(rin);
    if (shares) continue;
    st->groups.parent[rout] = static_cast<int>(rin);
    st->first[rin] = std::min(st->first[rin], st->first[rout]);
    st->last[rin] = st->last[rout];
    ++shared;
  }
  return shared;
}

OpThreads assign_op_threads(const OpSchedule& schedule, size_t n_ops) {
  OpThreads ot{std::vector<int>(n_ops, -1), std::vector<int>(n_ops, 0), std::vector<int>(n_ops, 0)};
  int chain_id = 0;
  for (const OpStep& step : schedule.steps) {
    if (step.split) ot.writer[step.ops[0]] = kEveryThread;
    for (size_t k = 0; k < step.chain_count(); ++k, ++chain_id)
      for (uint32_t j = step.chain_begin[k]; j < step.chain_begin[k + 1]; ++j) {
        ot.chain_of_op[step.ops[j]] = chain_id;
        ot.position[step.ops[j]] = static_cast<int>(j - step.chain_begin[k]);
        ot.writer[step.ops[j]] = step.chain_thread[k];
      }
  }
  return ot;
}

ChainBuffers find_chain_buffers(const fb::Model& g, const ArenaPlan& plan, const OpThreads& ot, Storage* st) {
  const size_t n_tensors = g.tensors()->size();
  constexpr int kUntouched = -2;
  ChainBuffers cb{std::vector<int>(n_tensors, kUntouched), std::vector<int>(n_tensors, 0), std::vector<int>(n_tensors, 0)};
  for (uint32_t i = 0; i < g.ops()->size(); ++i) {
    if (!plan.op_enabled[i]) continue;
    const fb::Op* op = g.ops()->Get(i);
    auto note = [&](int32_t t) {
      const size_t r = static_cast<size_t>(st->groups.root(t));
      const int c = st->pinned[r] || st->pinned[static_cast<size_t>(t)] ? -1 : ot.chain_of_op[i];
      const int at = ot.position[i];
      if (cb.root_chain[r] == kUntouched) {
        cb.root_chain[r] = c;
        cb.chain_first[r] = cb.chain_last[r] = at;
      } else if (cb.root_chain[r] != c) {
        cb.root_chain[r] = -1;
      } else {
        cb.chain_first[r] = std::min(cb.chain_first[r], at);
        cb.chain_last[r] = std::max(cb.chain_last[r], at);
      }
    };
    for (int32_t t : *op->inputs()) note(t);
    for (int32_t t : *op->outputs()) note(t);
  }
  return cb;
}

// One request per storage root that anything touches, as large as its largest tensor;
// *request_of maps each root to its request (-1 for none).
std::vector<BufferRequest> buffer_requests(const fb::Model& g, const ChainBuffers& cb, Storage* st,
                                           std::vector<int>* request_of) {
  const size_t n_tensors = g.tensors()->size();
  std::vector<BufferRequest> requests;
  request_of->assign(n_tensors, -1);
  std::vector<int64_t> root_bytes(n_tensors, 0);
  for (uint32_t t = 0; t < n_tensors; ++t) {
    const size_t r = static_cast<size_t>(st->groups.root(static_cast<int>(t)));
    root_bytes[r] = std::max(root_bytes[r], tensor_bytes(*g.tensors()->Get(t)));
  }
  for (uint32_t r = 0; r < n_tensors; ++r) {
    if (st->groups.root(static_cast<int>(r)) != static_cast<int>(r) || st->first[r] == kUnused) continue;
    (*request_of)[r] = static_cast<int>(requests.size());
    BufferRequest q{static_cast<size_t>(root_bytes[r]) + kTensorSlackBytes, st->first[r], st->last[r]};
    if (cb.root_chain[r] >= 0) {
      q.chain = cb.root_chain[r];
      q.chain_first = cb.chain_first[r];
      q.chain_last = cb.chain_last[r];
    }
    requests.push_back(q);
  }
  return requests;
}

// Every write of a frame, in the element size of the session, with the thread that makes it:
// what the writer-aware planner (2+ threads) places the buffers by.
std::vector<BufferWrite> buffer_writes(const fb::Model& g, const ArenaPlan& plan, const OpThreads& ot,
                                       const std::vector<int>& request_of, size_t element_bytes, Storage* st) {
  std::vector<BufferWrite> writes;
  for (uint32_t i = 0; i < g.ops()->size(); ++i) {
    if (!plan.op_enabled[i]) continue;
    const fb::Op* op = g.ops()->Get(i);
    for (int32_t t : *op->outputs()) {
      const int req = request_of[static_cast<size_t>(st->groups.root(t))];
      if (req < 0) continue;
      const fb::Tensor* x = g.tensors()->Get(static_cast<uint32_t>(t));
      BufferWrite w;
      w.request = static_cast<size_t>(req);
      w.step = plan.schedule.step_of_op[i];
      w.offset = x->view_of() >= 0 ? static_cast<size_t>(x->view_offset()) * element_bytes : 0;
      w.bytes = static_cast<size_t>(tensor_bytes(*x)) / 4 * element_bytes;
      w.thread = ot.writer[i];
      writes.push_back(w);
    }
  }
  return writes;
}

// Each tensor's byte offset: its root's place, plus a view's offset into its base.
std::vector<int64_t> tensor_offsets(const fb::Model& g, const MemoryPlan& mp, const std::vector<int>& request_of,
                                    Storage* st) {
  const size_t n_tensors = g.tensors()->size();
  std::vector<int64_t> offsets(n_tensors, -1);
  for (uint32_t t = 0; t < n_tensors; ++t) {
    const int req = request_of[static_cast<size_t>(st->groups.root(static_cast<int>(t)))];
    if (req < 0) continue;
    const fb::Tensor* x = g.tensors()->Get(t);
    const int64_t view_bytes = x->view_of() >= 0 ? x->view_offset() * 4 : 0;
    offsets[t] = static_cast<int64_t>(mp.offsets[static_cast<size_t>(req)]) + view_bytes;
  }
  return offsets;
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
  ArenaPlan plan;
  plan.op_enabled = mark_enabled_ops(g, wanted_outputs);
  plan.schedule = schedule_ops(g, plan.op_enabled, options.threads);
  Storage storage = group_views(g);
  measure_lifetimes(g, plan, &storage);
  plan.in_place_ops = share_in_place(g, plan, &storage);
  const OpThreads op_threads = assign_op_threads(plan.schedule, g.ops()->size());
  const ChainBuffers chain_buffers = find_chain_buffers(g, plan, op_threads, &storage);
  std::vector<int> request_of;
  const std::vector<BufferRequest> requests = buffer_requests(g, chain_buffers, &storage, &request_of);
  MemoryPlan mp;
  if (options.threads < 2) {
    mp = plan_memory(requests, kArenaAlignment);
  } else {
    const std::vector<BufferWrite> writes = buffer_writes(g, plan, op_threads, request_of, options.element_bytes, &storage);
    mp = plan_memory_by_writer(requests, writes, options.threads, kArenaAlignment);
    if (options.count_cross_thread_writes) {
      plan.cross_thread_write_bytes = cross_thread_write_bytes(requests, writes, options.threads, mp);
      plan.cross_thread_write_bytes_by_size =
          cross_thread_write_bytes(requests, writes, options.threads, plan_memory(requests, kArenaAlignment));
    }
  }
  plan.arena_bytes = mp.arena_bytes;
  plan.tensor_offset = tensor_offsets(g, mp, request_of, &storage);
  return plan;
}

}  // namespace egp

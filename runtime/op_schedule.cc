#include "runtime/op_schedule.h"

#include <algorithm>
#include <numeric>

#include "runtime/op_cost.h"

namespace egp {
namespace {

// Enough chains per thread for the shares to even out, and none above a thread's share of the work.
constexpr size_t kMinChainsPerThread = 4;

// A view's base (the loader refuses views of views), or the tensor itself.
int32_t storage_root(const fb::Model& g, int32_t t) {
  const int32_t base = g.tensors()->Get(static_cast<uint32_t>(t))->view_of();
  return base >= 0 ? base : t;
}

// Per op, the later enabled ops that read bytes it writes. A view's readers depend on every writer
// of its base: coarser than needed, never wrong. Graph order is a topological order.
std::vector<std::vector<uint32_t>> consumers(const fb::Model& g, const std::vector<bool>& enabled) {
  const uint32_t n_ops = g.ops()->size();
  std::vector<std::vector<uint32_t>> writers(g.tensors()->size());
  std::vector<std::vector<uint32_t>> succs(n_ops);
  for (uint32_t j = 0; j < n_ops; ++j) {
    if (!enabled[j]) continue;
    const fb::Op* op = g.ops()->Get(j);
    for (int32_t t : *op->inputs())
      for (uint32_t w : writers[static_cast<size_t>(storage_root(g, t))])
        if (succs[w].empty() || succs[w].back() != j) succs[w].push_back(j);
    for (int32_t t : *op->outputs()) writers[static_cast<size_t>(storage_root(g, t))].push_back(j);
  }
  return succs;
}

struct Components {
  std::vector<uint32_t> parent;
  std::vector<uint64_t> cost;
  uint32_t root(uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
};

// The start of the longest tail of the op list whose ops fall into kMinChainsPerThread independent
// chains per thread, none with more than 1/threads of the tail's cost; n_ops when there is none.
uint32_t find_chain_tail(const fb::Model& g, const std::vector<bool>& enabled, const std::vector<std::vector<uint32_t>>& succs,
                         int threads) {
  const uint32_t n_ops = g.ops()->size();
  Components c{std::vector<uint32_t>(n_ops), std::vector<uint64_t>(n_ops, 0)};
  std::iota(c.parent.begin(), c.parent.end(), 0u);
  uint64_t total = 0, largest = 0;
  size_t chains = 0;
  uint32_t first = n_ops;
  for (uint32_t i = n_ops; i-- > 0;) {
    if (!enabled[i]) continue;
    c.cost[i] = std::max<uint64_t>(1, op_cost(*g.ops()->Get(i), g));
    total += c.cost[i];
    ++chains;
    for (uint32_t s : succs[i]) {
      const uint32_t a = c.root(i), b = c.root(s);
      if (a == b) continue;
      c.parent[b] = a;
      c.cost[a] += c.cost[b];
      --chains;
    }
    largest = std::max(largest, c.cost[c.root(i)]);
    if (chains >= kMinChainsPerThread * static_cast<size_t>(threads) && largest * static_cast<uint64_t>(threads) <= total)
      first = i;
  }
  return first;
}

// The tail's chains, each in graph order, dealt to threads as pthreadpool will: thread t gets the
// t-th share of the list by count, so each share is filled greedily by cost, largest chains first
// (a thread that finishes early takes the small ones at the end of another's share).
OpStep chain_step(const fb::Model& g, const std::vector<bool>& enabled, const std::vector<std::vector<uint32_t>>& succs,
                  uint32_t first, int threads) {
  const uint32_t n_ops = g.ops()->size();
  Components c{std::vector<uint32_t>(n_ops), std::vector<uint64_t>(n_ops, 0)};
  std::iota(c.parent.begin(), c.parent.end(), 0u);
  for (uint32_t i = first; i < n_ops; ++i)
    if (enabled[i])
      for (uint32_t s : succs[i]) c.parent[c.root(s)] = c.root(i);
  std::vector<std::vector<uint32_t>> chains;
  std::vector<uint64_t> chain_cost;
  std::vector<int> chain_of(n_ops, -1);
  for (uint32_t i = first; i < n_ops; ++i) {
    if (!enabled[i]) continue;
    const uint32_t r = c.root(i);
    if (chain_of[r] < 0) {
      chain_of[r] = static_cast<int>(chains.size());
      chains.emplace_back();
      chain_cost.push_back(0);
    }
    chains[static_cast<size_t>(chain_of[r])].push_back(i);
    chain_cost[static_cast<size_t>(chain_of[r])] += op_cost(*g.ops()->Get(i), g);
  }
  const size_t n = chains.size(), t_count = static_cast<size_t>(threads);
  std::vector<size_t> by_cost(n);
  std::iota(by_cost.begin(), by_cost.end(), size_t{0});
  std::stable_sort(by_cost.begin(), by_cost.end(), [&](size_t a, size_t b) { return chain_cost[a] > chain_cost[b]; });
  std::vector<std::vector<size_t>> share(t_count);
  std::vector<uint64_t> load(t_count, 0);
  for (size_t k : by_cost) {
    size_t best = t_count;
    for (size_t t = 0; t < t_count; ++t) {
      const size_t capacity = n / t_count + (t < n % t_count ? 1 : 0);
      if (share[t].size() < capacity && (best == t_count || load[t] < load[best])) best = t;
    }
    share[best].push_back(k);
    load[best] += chain_cost[k];
  }
  OpStep step;
  for (size_t t = 0; t < t_count; ++t)
    for (size_t k : share[t]) {
      step.chain_begin.push_back(static_cast<uint32_t>(step.ops.size()));
      step.chain_thread.push_back(static_cast<int>(t));
      step.ops.insert(step.ops.end(), chains[k].begin(), chains[k].end());
    }
  step.chain_begin.push_back(static_cast<uint32_t>(step.ops.size()));
  return step;
}

}  // namespace

OpSchedule schedule_ops(const fb::Model& g, const std::vector<bool>& enabled, int threads) {
  const uint32_t n_ops = g.ops()->size();
  OpSchedule schedule;
  schedule.step_of_op.assign(n_ops, -1);
  std::vector<std::vector<uint32_t>> succs;
  if (threads >= 2) succs = consumers(g, enabled);
  const uint32_t tail = threads >= 2 ? find_chain_tail(g, enabled, succs, threads) : n_ops;
  for (uint32_t i = 0; i < tail; ++i) {
    if (!enabled[i]) continue;
    schedule.step_of_op[i] = static_cast<int>(schedule.steps.size());
    OpStep step;
    step.ops = {i};
    step.split = worth_parallel(*g.ops()->Get(i), g);
    schedule.steps.push_back(std::move(step));
  }
  if (tail < n_ops) {
    for (uint32_t i = tail; i < n_ops; ++i)
      if (enabled[i]) schedule.step_of_op[i] = static_cast<int>(schedule.steps.size());
    schedule.steps.push_back(chain_step(g, enabled, succs, tail, threads));
  }
  return schedule;
}

}  // namespace egp

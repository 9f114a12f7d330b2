#include "runtime/memory_planner.h"

#include <algorithm>
#include <numeric>

namespace egp {
namespace {

size_t round_up(size_t v, size_t alignment) { return (v + alignment - 1) & ~(alignment - 1); }

}  // namespace

bool live_together(const BufferRequest& a, const BufferRequest& b) {
  if (a.first_use > b.last_use || b.first_use > a.last_use) return false;
  // One chain runs its ops in turn on one thread.
  if (a.chain >= 0 && a.chain == b.chain) return a.chain_first <= b.chain_last && b.chain_first <= a.chain_last;
  return true;
}

MemoryPlan plan_memory(const std::vector<BufferRequest>& requests, size_t alignment) {
  MemoryPlan plan;
  plan.offsets.assign(requests.size(), 0);
  std::vector<size_t> order(requests.size());
  std::iota(order.begin(), order.end(), size_t{0});
  // Ties broken by first use, then index, so the plan is deterministic.
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (requests[a].bytes != requests[b].bytes) return requests[a].bytes > requests[b].bytes;
    return requests[a].first_use < requests[b].first_use;
  });

  struct Placed {
    size_t offset, end;
  };
  std::vector<size_t> placed;  // indices into requests, already given offsets
  std::vector<Placed> busy;
  for (size_t idx : order) {
    const size_t bytes = round_up(requests[idx].bytes, alignment);
    if (bytes == 0) continue;
    busy.clear();
    for (size_t other : placed)
      if (live_together(requests[idx], requests[other]))
        busy.push_back({plan.offsets[other], plan.offsets[other] + round_up(requests[other].bytes, alignment)});
    std::sort(busy.begin(), busy.end(), [](const Placed& a, const Placed& b) { return a.offset < b.offset; });
    // Best fit: the smallest gap that holds the buffer; otherwise after everything it overlaps.
    size_t cursor = 0, best = static_cast<size_t>(-1), best_gap = static_cast<size_t>(-1);
    for (const Placed& p : busy) {
      if (p.offset >= cursor + bytes && p.offset - cursor < best_gap) {
        best = cursor;
        best_gap = p.offset - cursor;
      }
      cursor = std::max(cursor, p.end);
    }
    const size_t offset = best != static_cast<size_t>(-1) ? best : cursor;
    plan.offsets[idx] = offset;
    plan.arena_bytes = std::max(plan.arena_bytes, offset + bytes);
    placed.push_back(idx);
  }
  return plan;
}

}  // namespace egp

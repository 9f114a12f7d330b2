#include "runtime/writer_aware_planner.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace egp {
namespace {

constexpr int kNobody = -1;
constexpr size_t kUnbounded = std::numeric_limits<size_t>::max();

size_t round_up(size_t v, size_t alignment) { return (v + alignment - 1) & ~(alignment - 1); }

// Which thread wrote each byte last: runs from one start to the next, each with one writer;
// past the last start, nobody.
class WriterMap {
 public:
  void assign(size_t begin, size_t end, int writer) {
    if (begin >= end) return;
    const int after = writer_at(end);
    const size_t first = run_containing(begin);
    // Drop the runs that start inside [begin, end); the run holding `begin` keeps its head.
    size_t erase_from = runs_[first].first < begin ? first + 1 : first;
    size_t erase_to = erase_from;
    while (erase_to < runs_.size() && runs_[erase_to].first < end) ++erase_to;
    runs_.erase(runs_.begin() + static_cast<std::ptrdiff_t>(erase_from), runs_.begin() + static_cast<std::ptrdiff_t>(erase_to));
    runs_.insert(runs_.begin() + static_cast<std::ptrdiff_t>(erase_from), {begin, writer});
    if (erase_from + 1 >= runs_.size() || runs_[erase_from + 1].first != end)
      runs_.insert(runs_.begin() + static_cast<std::ptrdiff_t>(erase_from + 1), {end, after});
    merge_around(erase_from);
  }

  // Bytes of [begin, end) some thread other than `writer` wrote last.
  size_t foreign_bytes(size_t begin, size_t end, int writer) const {
    size_t foreign = 0;
    for (size_t i = run_containing(begin); i < runs_.size() && runs_[i].first < end; ++i) {
      if (runs_[i].second == kNobody || runs_[i].second == writer) continue;
      const size_t run_end = i + 1 < runs_.size() ? runs_[i + 1].first : kUnbounded;
      foreign += std::min(end, run_end) - std::max(begin, runs_[i].first);
    }
    return foreign;
  }

  // Where the writer changes, within [begin, end).
  void changes(size_t begin, size_t end, std::vector<size_t>* out) const {
    for (size_t i = run_containing(begin); i < runs_.size() && runs_[i].first < end; ++i)
      if (runs_[i].first >= begin) out->push_back(runs_[i].first);
  }

  // The runs with a writer, for a buffer's own pattern.
  std::vector<std::pair<size_t, int>> runs() const { return runs_; }

 private:
  int writer_at(size_t pos) const { return runs_[run_containing(pos)].second; }
  size_t run_containing(size_t pos) const {
    const auto it = std::upper_bound(runs_.begin(), runs_.end(), pos,
                                     [](size_t p, const std::pair<size_t, int>& r) { return p < r.first; });
    return static_cast<size_t>(it - runs_.begin()) - 1;
  }
  void merge_around(size_t i) {
    const size_t from = i > 0 ? i - 1 : 0;
    for (size_t k = std::min(from + 3, runs_.size() - 1); k > from; --k)
      if (runs_[k].second == runs_[k - 1].second) runs_.erase(runs_.begin() + static_cast<std::ptrdiff_t>(k));
  }

  std::vector<std::pair<size_t, int>> runs_{{0, kNobody}};
};

// The consecutive parts of a write, one per writing thread.
template <typename Fn>
void for_each_part(const BufferWrite& w, int threads, Fn&& fn) {
  if (w.thread != kEveryThread) {
    fn(w.offset, w.offset + w.bytes, w.thread);
    return;
  }
  const size_t n = static_cast<size_t>(threads);
  for (size_t k = 0; k < n; ++k) fn(w.offset + w.bytes * k / n, w.offset + w.bytes * (k + 1) / n, static_cast<int>(k));
}

struct PatternRun {
  size_t begin, end;
  int writer;
};

// Per request, who writes each of its bytes first in a frame (bytes nobody writes are left out):
// what its place should have been last written by.
std::vector<std::vector<PatternRun>> first_writers(const std::vector<BufferRequest>& requests,
                                                   const std::vector<BufferWrite>& writes, int threads) {
  std::vector<std::vector<size_t>> by_request(requests.size());
  for (size_t i = 0; i < writes.size(); ++i) by_request[writes[i].request].push_back(i);
  std::vector<std::vector<PatternRun>> patterns(requests.size());
  for (size_t r = 0; r < requests.size(); ++r) {
    std::vector<size_t>& ws = by_request[r];
    // Latest first, so that earlier writes overwrite them.
    std::stable_sort(ws.begin(), ws.end(), [&](size_t a, size_t b) { return writes[a].step > writes[b].step; });
    WriterMap map;
    for (size_t i : ws) for_each_part(writes[i], threads, [&](size_t b, size_t e, int k) { map.assign(b, e, k); });
    const auto runs = map.runs();
    for (size_t i = 0; i + 1 < runs.size(); ++i)
      if (runs[i].second != kNobody) patterns[r].push_back({runs[i].first, runs[i + 1].first, runs[i].second});
  }
  return patterns;
}

struct Timeline {
  int first_step = 0;
  std::vector<std::vector<size_t>> born;    // per step: requests first used then, largest first
  std::vector<std::vector<size_t>> writes;  // per step: indices into the writes
};

Timeline make_timeline(const std::vector<BufferRequest>& requests, const std::vector<BufferWrite>& writes) {
  int lo = 0, hi = 0;
  for (const BufferRequest& r : requests) {
    lo = std::min(lo, r.first_use);
    hi = std::max(hi, r.last_use);
  }
  for (const BufferWrite& w : writes) {
    lo = std::min(lo, w.step);
    hi = std::max(hi, w.step);
  }
  Timeline t;
  t.first_step = lo;
  t.born.resize(static_cast<size_t>(hi - lo + 1));
  t.writes.resize(t.born.size());
  for (size_t r = 0; r < requests.size(); ++r) t.born[static_cast<size_t>(requests[r].first_use - lo)].push_back(r);
  for (auto& b : t.born)
    std::stable_sort(b.begin(), b.end(), [&](size_t a, size_t c) { return requests[a].bytes > requests[c].bytes; });
  for (size_t i = 0; i < writes.size(); ++i) t.writes[static_cast<size_t>(writes[i].step - lo)].push_back(i);
  return t;
}

// One frame of writes under a plan, from `map`; returns the bytes written over another thread's.
size_t replay_frame(const Timeline& t, const std::vector<BufferWrite>& writes, int threads, const MemoryPlan& plan,
                    WriterMap* map) {
  size_t foreign = 0;
  for (const auto& at_step : t.writes)
    for (size_t i : at_step) {
      const size_t base = plan.offsets[writes[i].request];
      for_each_part(writes[i], threads, [&](size_t b, size_t e, int k) {
        foreign += map->foreign_bytes(base + b, base + e, k);
        map->assign(base + b, base + e, k);
      });
    }
  return foreign;
}

class TimeOrderedPlacer {
 public:
  TimeOrderedPlacer(const std::vector<BufferRequest>& requests, const std::vector<std::vector<PatternRun>>& patterns,
                    size_t alignment)
      : requests_(requests), patterns_(patterns), alignment_(alignment) {}

  MemoryPlan place(const Timeline& t, const std::vector<BufferWrite>& writes, int threads, WriterMap owners) {
    MemoryPlan plan;
    plan.offsets.assign(requests_.size(), 0);
    std::vector<size_t> live;  // placed, and not dead before this step
    for (size_t s = 0; s < t.born.size(); ++s) {
      const int step = t.first_step + static_cast<int>(s);
      live.erase(std::remove_if(live.begin(), live.end(), [&](size_t r) { return requests_[r].last_use < step; }), live.end());
      for (size_t r : t.born[s]) {
        const size_t bytes = round_up(requests_[r].bytes, alignment_);
        if (bytes == 0) continue;
        plan.offsets[r] = best_offset(r, bytes, live, plan, owners);
        plan.arena_bytes = std::max(plan.arena_bytes, plan.offsets[r] + bytes);
        live.push_back(r);
      }
      for (size_t i : t.writes[s]) {
        const size_t base = plan.offsets[writes[i].request];
        for_each_part(writes[i], threads, [&](size_t b, size_t e, int k) { owners.assign(base + b, base + e, k); });
      }
    }
    return plan;
  }

 private:
  static size_t growth_cost(size_t x, size_t bytes, size_t top) {
    return x + bytes > top ? static_cast<size_t>(kArenaGrowthCost * static_cast<double>(x + bytes - top)) : 0;
  }

  // Growth plus bytes over another thread's, counted only until they reach `bound`.
  size_t cost(size_t r, size_t x, size_t bytes, size_t top, const WriterMap& owners, size_t bound) const {
    size_t c = growth_cost(x, bytes, top);
    for (const PatternRun& p : patterns_[r]) {
      if (c >= bound) break;
      c += owners.foreign_bytes(x + p.begin, x + p.end, p.writer);
    }
    return c;
  }

  size_t best_offset(size_t r, size_t bytes, const std::vector<size_t>& live, const MemoryPlan& plan,
                     const WriterMap& owners) {
    busy_.clear();
    for (size_t o : live)
      if (live_together(requests_[r], requests_[o]))
        busy_.push_back({plan.offsets[o], plan.offsets[o] + round_up(requests_[o].bytes, alignment_)});
    std::sort(busy_.begin(), busy_.end());
    std::vector<size_t> edges{0, bytes};
    for (const PatternRun& p : patterns_[r]) {
      edges.push_back(p.begin);
      edges.push_back(p.end);
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    // Offsets worth a look: each free gap's ends, and where a change of writer in the arena
    // meets a change of writer in this buffer.
    candidates_.clear();
    auto add_gap = [&](size_t g0, size_t g1) {
      if (g1 != kUnbounded && g1 - g0 < bytes) return;
      const size_t last = g1 == kUnbounded ? kUnbounded : g1 - bytes;
      candidates_.push_back(g0);
      if (last != kUnbounded) candidates_.push_back(last);
      changes_.clear();
      owners.changes(g0, last == kUnbounded ? kUnbounded : last + bytes, &changes_);
      for (size_t c : changes_)
        for (size_t q : edges) {
          if (c < q) continue;
          const size_t x = (c - q) & ~(alignment_ - 1);
          if (x >= g0 && x <= last) candidates_.push_back(x);
        }
    };
    size_t cursor = 0;
    for (const auto& [b, e] : busy_) {
      if (b > cursor) add_gap(cursor, b);
      cursor = std::max(cursor, e);
    }
    add_gap(cursor, kUnbounded);
    std::sort(candidates_.begin(), candidates_.end());
    candidates_.erase(std::unique(candidates_.begin(), candidates_.end()), candidates_.end());
    size_t best = kUnbounded, best_cost = kUnbounded;
    for (size_t x : candidates_) {  // ascending: the lowest offset wins a tie
      if (growth_cost(x, bytes, plan.arena_bytes) >= best_cost) break;  // and so would every later one
      const size_t c = cost(r, x, bytes, plan.arena_bytes, owners, best_cost);
      if (c < best_cost) {
        best_cost = c;
        best = x;
      }
    }
    return best;
  }

  const std::vector<BufferRequest>& requests_;
  const std::vector<std::vector<PatternRun>>& patterns_;
  size_t alignment_;
  std::vector<std::pair<size_t, size_t>> busy_;
  std::vector<size_t> changes_;
  std::vector<size_t> candidates_;
};

}  // namespace

MemoryPlan plan_memory_by_writer(const std::vector<BufferRequest>& requests, const std::vector<BufferWrite>& writes,
                                 int threads, size_t alignment) {
  const Timeline timeline = make_timeline(requests, writes);
  const auto patterns = first_writers(requests, writes, threads);
  TimeOrderedPlacer placer(requests, patterns, alignment);
  // A frame starts where the last one left the arena: plan once from an unwritten arena, then
  // again from what a frame under that first plan leaves behind.
  MemoryPlan plan = placer.place(timeline, writes, threads, WriterMap());
  WriterMap left;
  replay_frame(timeline, writes, threads, plan, &left);
  return placer.place(timeline, writes, threads, left);
}

size_t cross_thread_write_bytes(const std::vector<BufferRequest>& requests, const std::vector<BufferWrite>& writes,
                                int threads, const MemoryPlan& plan) {
  const Timeline timeline = make_timeline(requests, writes);
  WriterMap map;
  replay_frame(timeline, writes, threads, plan, &map);
  return replay_frame(timeline, writes, threads, plan, &map);
}

}  // namespace egp

// egopose bench MODEL.egp [--threads N] [--fixed-threads | --alternate] [--busy-threads K] [--runs R]
//               [--precision P] [--json] [--profile]
// Load, prepare, first-run, median, min and max latency, peak RSS, the frames per thread count and
// (with --profile) time per op type.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "apps/egopose/cli_args.h"
#include "apps/egopose/commands.h"
#include "apps/egopose/median.h"
#include "apps/egopose/network_input.h"
#include "apps/egopose/process_stats.h"
#include "kernels/isa.h"
#include "kernels/kernel_table.h"
#include "runtime/session.h"

namespace egp::cli {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// The kernels the session runs: the detected ISA unless EGP_FORCE_ISA picked another.
const char* isa_in_use() { return kernels::isa_name(kernels::best_kernel_table().isa); }

// --alternate: the timed frames ran on N threads and 1 in turn.
struct AlternateResult {
  double many_median = 0, many_min = 0, one_median = 0, one_min = 0;
  double ratio_of_medians = 0;  // N-thread median / 1-thread median
  double median_pair_ratio = 0;  // the median of N / 1 over adjacent frames: robust to drift
  int pairs = 0;
};

struct BenchResult {
  double load_ms = 0, prepare_ms = 0, first_ms = 0, median_ms = 0, min_ms = 0, max_ms = 0;
  size_t peak_rss = 0, arena = 0, packed = 0;
  int runs = 0, threads = 1, busy_threads = 0;
  Precision precision = Precision::kAuto;
  bool alternate = false;
  AlternateResult alt;
};

// Splits the frame times by the thread count each ran on and pairs adjacent frames.
AlternateResult alternate_result(const std::vector<double>& times, const std::vector<int>& threads) {
  AlternateResult a;
  std::vector<double> many, one, ratios;
  for (size_t i = 0; i < times.size(); ++i) (threads[i] == 1 ? one : many).push_back(times[i]);
  for (size_t i = 0; i + 1 < times.size(); i += 2) {
    const bool first_is_one = threads[i] == 1;
    if (first_is_one == (threads[i + 1] == 1)) continue;
    ratios.push_back(first_is_one ? times[i + 1] / times[i] : times[i] / times[i + 1]);
  }
  if (many.empty() || one.empty()) return a;
  a.many_median = median(many);
  a.many_min = *std::min_element(many.begin(), many.end());
  a.one_median = median(one);
  a.one_min = *std::min_element(one.begin(), one.end());
  a.ratio_of_medians = a.many_median / a.one_median;
  a.median_pair_ratio = median(ratios);
  a.pairs = static_cast<int>(ratios.size());
  return a;
}

// Threads that keep a core busy while the timed runs go on, as an app's render thread would.
class BusyThreads {
 public:
  explicit BusyThreads(int n) {
    for (int i = 0; i < n; ++i)
      threads_.emplace_back([this] {
        volatile double x = 1.0;
        while (!stop_.load(std::memory_order_relaxed)) x = x * 1.0000001 + 1e-9;
      });
  }
  ~BusyThreads() {
    stop_ = true;
    for (auto& t : threads_) t.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

// "2 threads: 15 frames, 1 thread: 5 frames": where the timed frames ran (ThreadChoice).
std::string frames_per_count(const Session& s) {
  const ThreadChoice& c = s.thread_choice();
  std::string r;
  for (int i = 0; i < c.candidate_count(); ++i)
    r += (i ? ", " : "") + std::to_string(c.threads_of(i)) + (c.threads_of(i) == 1 ? " thread: " : " threads: ") +
         std::to_string(c.frames_on(i)) + " frames";
  return r;
}

void print_text(const std::string& path, const BenchResult& r, const Session& s, bool profile) {
  std::printf("model %s: %zu ops, isa %s, %d thread(s)%s, %d busy thread(s), %s\n", path.c_str(), s.enabled_op_count(),
              isa_in_use(), r.threads, r.alternate ? " alternating" : s.thread_choice().candidate_count() > 1 ? " adaptive" : "", r.busy_threads,
              precision_name(s.precision()));
  std::printf("frames on %s (%llu abandoned as losing)\n", frames_per_count(s).c_str(),
              static_cast<unsigned long long>(s.abandoned_frames()));
  std::printf("load %.2f ms  prepare %.2f ms  first run %.2f ms\n", r.load_ms, r.prepare_ms, r.first_ms);
  std::printf("median %.3f ms  min %.3f ms  max %.3f ms  over %d runs\n", r.median_ms, r.min_ms, r.max_ms, r.runs);
  if (r.alternate) {
    std::printf("alternated: %d threads median %.3f ms (min %.3f), 1 thread median %.3f ms (min %.3f)\n", r.threads,
                r.alt.many_median, r.alt.many_min, r.alt.one_median, r.alt.one_min);
    std::printf("ratio %dT/1T: %.3f of the medians, %.3f median over %d adjacent pairs\n", r.threads, r.alt.ratio_of_medians,
                r.alt.median_pair_ratio, r.alt.pairs);
  }
  std::printf("arena %.2f MB  packed weights %.2f MB  peak RSS %.2f MB\n", r.arena / 1e6, r.packed / 1e6, r.peak_rss / 1e6);
  if (!profile) return;
  std::vector<OpTiming> p = s.profile();
  std::sort(p.begin(), p.end(), [](const OpTiming& a, const OpTiming& b) { return a.total_ms > b.total_ms; });
  double total = 0;
  for (const auto& t : p) total += t.total_ms;
  std::printf("parallel regions per frame: %.1f (each ends at a barrier; 0 on one thread)\n", s.parallel_regions_per_frame());
  std::printf("chains side by side: %zu ops in %zu chains\n", s.chained_ops(), s.chains());
  std::printf("writes over another thread's bytes (planned): %.2f MB per frame, %.2f MB under the size-ordered plan\n",
              s.cross_thread_write_bytes() / 1e6, s.cross_thread_write_bytes_by_size() / 1e6);
  std::printf("%-20s %10s %8s %7s\n", "op type", "ms/run", "calls", "share");
  const double runs = r.runs + 1;
  for (const auto& t : p)
    std::printf("%-20s %10.3f %8.0f %6.1f%%\n", t.type.c_str(), t.total_ms / runs, t.calls / runs, 100 * t.total_ms / total);
}

void print_json(const BenchResult& r, const Session& s, bool profile) {
  const ThreadChoice& c = s.thread_choice();
  std::printf("{\"threads\": %d, \"adaptive\": %s, \"busy_threads\": %d, \"frames_per_thread_count\": {", r.threads,
              c.candidate_count() > 1 ? "true" : "false", r.busy_threads);
  for (int i = 0; i < c.candidate_count(); ++i)
    std::printf("%s\"%d\": %llu", i ? ", " : "", c.threads_of(i), static_cast<unsigned long long>(c.frames_on(i)));
  std::printf("}, \"runs\": %d, \"load_ms\": %.3f, \"prepare_ms\": %.3f, \"first_run_ms\": %.3f, "
              "\"median_ms\": %.4f, \"min_ms\": %.4f, \"max_ms\": %.4f, \"peak_rss_bytes\": %zu, \"arena_bytes\": %zu, "
              "\"packed_weight_bytes\": %zu, \"ops\": %zu, \"isa\": \"%s\", \"precision\": \"%s\", \"abandoned_frames\": %llu",
              r.runs, r.load_ms, r.prepare_ms, r.first_ms, r.median_ms, r.min_ms, r.max_ms, r.peak_rss, r.arena,
              r.packed, s.enabled_op_count(), isa_in_use(), precision_name(s.precision()),
              static_cast<unsigned long long>(s.abandoned_frames()));
  if (r.alternate)
    std::printf(", \"alternate\": {\"many_median_ms\": %.4f, \"many_min_ms\": %.4f, \"one_median_ms\": %.4f, "
                "\"one_min_ms\": %.4f, \"ratio_of_medians\": %.4f, \"median_pair_ratio\": %.4f, \"pairs\": %d}",
                r.alt.many_median, r.alt.many_min, r.alt.one_median, r.alt.one_min, r.alt.ratio_of_medians,
                r.alt.median_pair_ratio, r.alt.pairs);
  std::vector<OpTiming> p = s.profile();
  if (profile && !p.empty()) {
    std::printf(", \"parallel_regions_per_frame\": %.2f", s.parallel_regions_per_frame());
    std::printf(", \"chained_ops\": %zu, \"chains\": %zu, \"cross_thread_write_bytes\": %zu, \"cross_thread_write_bytes_by_size\": %zu",
                s.chained_ops(), s.chains(), s.cross_thread_write_bytes(), s.cross_thread_write_bytes_by_size());
    std::printf(", \"profile_ms_per_run\": {");
    for (size_t i = 0; i < p.size(); ++i) std::printf("%s\"%s\": %.4f", i ? ", " : "", p[i].type.c_str(), p[i].total_ms / (r.runs + 1));
    std::printf("}");
  }
  std::printf("}\n");
}

}  // namespace

const CommandSpec kBenchSpec = {
    "bench", "egopose bench MODEL.egp [--threads N] [--fixed-threads | --alternate] [--busy-threads K] [--runs R]\n"
    "                     [--input X.npy] [--precision P] [--json] [--profile]",
    "Loads and prepares the model, runs it on a fixed input and prints load, prepare,\n"
    "first-run, minimum, median and maximum latency, the arena and peak RSS, and the kernel ISA in use\n"
    "(EGP_FORCE_ISA=scalar|avx2|avx512|neon overrides it).\n\n"
    "  --threads N       0 (default): one per available core; more than the cores are capped.\n"
    "                    Each frame runs on whichever of 1, N-1 and N threads was fastest lately\n"
    "  --fixed-threads   every frame on N threads (to measure one count)\n"
    "  --alternate       frames alternate between N threads and 1 (N >= 2), to compare the two\n"
    "                    through the same load: medians of each and their ratio\n"
    "  --busy-threads K  K threads spin while the runs are timed, as an app's render thread would\n"
    "  --runs R          timed runs after the first (default 20)\n"
    "  --input X.npy     the input, as for egopose run (NCHW or NHWC); default: uniform noise in\n"
    "                    the normalised range of a frame (about 5 % slower here than a real image)\n"
    "  --precision P     auto (default: fp16 where the CPU has FP16 arithmetic and the weights are\n"
    "                    fp16), fp32 or fp16 (fails on a CPU without FP16 arithmetic)\n"
    "  --json            one JSON object instead of text\n"
    "  --profile         time per op type, parallel regions per frame, the ops run as chains side\n"
    "                    by side, and the bytes the arena plan has threads write over another's\n\n"
    "Exit codes: 0 ok, 1 error (the message names the file or value), 2 wrong command line.\n",
    {"threads", "runs", "busy-threads", "precision", "input"},
    {"json", "profile", "fixed-threads", "alternate"}};

int bench_command(int argc, char** argv) {
  Args args;
  if (const int code = parse_command_line(kBenchSpec, argc, argv, &args); code >= 0) return code;
  BenchResult r;
  Status st = args.get_int("threads", 0, 0, kMaxSessionThreads, &r.threads);
  if (st.ok()) st = args.get_int("runs", 20, 1, 100000, &r.runs);
  if (st.ok()) st = args.get_int("busy-threads", 0, 0, 64, &r.busy_threads);
  if (st.ok()) st = precision_option(args, &r.precision);
  if (!st.ok()) return usage_error(kBenchSpec, st.message());
  if (args.positional().size() != 1) return usage_error(kBenchSpec, "needs exactly one MODEL.egp");
  r.alternate = args.has("alternate");
  if (r.alternate && args.has("fixed-threads")) return usage_error(kBenchSpec, "--alternate and --fixed-threads exclude each other");

  const std::string path = args.positional()[0];
  std::unique_ptr<Model> model;
  auto t = Clock::now();
  st = Model::load_file(path, &model);
  r.load_ms = ms_since(t);
  if (!st.ok()) return report_failure("bench", st.to_string().c_str());
  SessionOptions options;
  options.threads = r.threads;
  options.adapt_threads = !args.has("fixed-threads");
  options.alternate_threads = r.alternate;
  options.profile = args.has("profile");
  options.precision = r.precision;
  std::unique_ptr<Session> session;
  t = Clock::now();
  st = Session::create(*model, options, &session);
  r.prepare_ms = ms_since(t);
  if (!st.ok()) return report_failure("bench", st.to_string().c_str());
  r.threads = session->threads();
  if (r.alternate && r.threads < 2)
    return report_failure("bench", ("--alternate needs at least 2 threads; the session has " + std::to_string(r.threads)).c_str());

  const TensorView& in = session->input();
  if (args.has("input")) {
    st = load_input(args.get("input"), in);
    if (!st.ok()) return report_failure("bench", st.to_string().c_str());
  } else {  // uniform noise in the normalized range of a real frame
    std::mt19937 rng(1234);
    std::uniform_real_distribution<float> dist(-2.0f, 2.5f);
    for (size_t i = 0; i < in.elements; ++i) in.data[i] = dist(rng);
  }

  t = Clock::now();
  st = session->run();
  r.first_ms = ms_since(t);
  std::vector<double> times;
  std::vector<int> threads_of_run;
  times.reserve(static_cast<size_t>(r.runs));
  threads_of_run.reserve(static_cast<size_t>(r.runs));
  {
    BusyThreads busy(r.busy_threads);
    for (int i = 0; st.ok() && i < r.runs; ++i) {
      t = Clock::now();
      st = session->run();
      times.push_back(ms_since(t));
      threads_of_run.push_back(session->last_run_threads());
    }
  }
  if (!st.ok()) return report_failure("bench", st.to_string().c_str());
  if (r.alternate) r.alt = alternate_result(times, threads_of_run);
  r.min_ms = *std::min_element(times.begin(), times.end());
  r.max_ms = *std::max_element(times.begin(), times.end());
  r.median_ms = median(times);
  r.peak_rss = peak_rss_bytes();
  r.arena = session->arena_bytes();
  r.packed = session->packed_weight_bytes();
  if (args.has("json")) {
    print_json(r, *session, options.profile);
  } else {
    print_text(path, r, *session, options.profile);
  }
  return 0;
}

}  // namespace egp::cli

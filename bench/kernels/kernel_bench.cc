// Kernel benchmarks on the network's real shapes (HMD-EgoPose at 256x256 input): the reference
// twin vs every ISA this machine can run, single-threaded, reporting bytes/s (bytes read + written
// once per call). At the end, a table of ref / optimized time ratios.
//
//   egp_kernel_bench [--benchmark_filter=swish] [--benchmark_min_time=0.2]
//                    [--benchmark_repetitions=3 --benchmark_report_aggregates_only=true] ...
#include <benchmark/benchmark.h>

#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "kernels/kernel_table.h"

namespace {

using egp::kernels::Activation;
using egp::kernels::FuseTransform;
using egp::kernels::KernelTable;

std::vector<float> random_tensor(size_t n, uint32_t seed, float lo = -4.0f, float hi = 4.0f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(lo, hi);
  std::vector<float> v(n);
  for (float& x : v) x = dist(rng);
  return v;
}

struct Case {
  std::string name;  // "kernel/shape"
  size_t bytes;      // moved per call
  std::function<void(const KernelTable&)> run;
};

size_t volume(int h, int w, int c) { return static_cast<size_t>(h) * static_cast<size_t>(w) * static_cast<size_t>(c); }

// Tensors live as long as the program; the cases capture raw pointers into them.
std::vector<std::unique_ptr<std::vector<float>>>& storage() {
  static std::vector<std::unique_ptr<std::vector<float>>> s;
  return s;
}
float* tensor(size_t n, uint32_t seed) {
  storage().push_back(std::make_unique<std::vector<float>>(random_tensor(n, seed)));
  return storage().back()->data();
}

std::vector<Case> make_cases() {
  std::vector<Case> cases;
  auto elementwise = [&](const char* kernel, int h, int w, int c) {
    const size_t n = volume(h, w, c);
    const float* x = tensor(n, 1);
    float* y = tensor(n, 2);
    const std::string name = std::string(kernel) + "/" + std::to_string(h) + "x" + std::to_string(w) + "x" + std::to_string(c);
    if (std::string(kernel) == "swish") {
      cases.push_back({name, 2 * n * sizeof(float), [=](const KernelTable& t) { t.swish(x, y, 0, n); }});
    } else {
      cases.push_back({name, 2 * n * sizeof(float), [=](const KernelTable& t) { t.sigmoid(x, y, 0, n); }});
    }
  };
  elementwise("swish", 128, 128, 96);
  elementwise("swish", 32, 32, 240);
  elementwise("sigmoid", 128, 128, 96);

  {  // residual add (no activation) and add + swish at 64x64x40
    const size_t n = volume(64, 64, 40);
    const float* a = tensor(n, 3);
    const float* b = tensor(n, 4);
    float* y = tensor(n, 5);
    cases.push_back({"add/64x64x40", 3 * n * sizeof(float), [=](const KernelTable& t) { t.add(a, b, y, 0, n, Activation::kNone); }});
    cases.push_back({"add_swish/64x64x40", 3 * n * sizeof(float),
                     [=](const KernelTable& t) { t.add(a, b, y, 0, n, Activation::kSwish); }});
  }
  {  // SE gate: squeeze (global average pool) and excite (channel scale) on 128x128x96
    const int c = 96;
    const size_t pixels = 128 * 128;
    const float* x = tensor(pixels * c, 6);
    const float* s = tensor(c, 7);
    float* y = tensor(pixels * c, 8);
    float* pooled = tensor(c, 9);
    cases.push_back({"global_average_pool/128x128x96", pixels * c * sizeof(float),
                     [=](const KernelTable& t) { t.global_average_pool(x, pixels, c, pooled, 0, c); }});
    cases.push_back({"channel_scale/128x128x96", 2 * pixels * c * sizeof(float),
                     [=](const KernelTable& t) { t.channel_scale(x, s, y, c, 0, pixels); }});
  }
  {  // BiFPN down-sampling pool: 3x3 s2 zero-SAME, 64x64x64 -> 32x32x64
    const egp::kernels::MaxPoolParams p = egp::kernels::maxpool_params_same(64, 64, 64, 3, 3, 2, 2);
    const float* x = tensor(volume(64, 64, 64), 10);
    float* y = tensor(volume(32, 32, 64), 11);
    cases.push_back({"maxpool2d_zero/64x64x64_3x3s2", (volume(64, 64, 64) + volume(32, 32, 64)) * sizeof(float),
                     [=](const KernelTable& t) { t.maxpool2d_zero(p, x, y, 0, p.out_h); }});
  }
  {  // standalone nearest upsample 16x16x64 -> 32x32x64
    const egp::kernels::Upsample2xParams p{16, 16, 64, 32, 32};
    const float* x = tensor(volume(16, 16, 64), 12);
    float* y = tensor(volume(32, 32, 64), 13);
    cases.push_back({"upsample2x_nearest/32x32x64", (volume(16, 16, 64) + volume(32, 32, 64)) * sizeof(float),
                     [=](const KernelTable& t) { t.upsample2x_nearest(p, x, y, 0, 32); }});
  }
  {  // the BiFPN nodes at P3 (32x32x64): top-down [P3, up(P4_td)], bottom-up [P4, P4_td, pool(P3_out)]
    egp::kernels::WeightedSumParams td{};
    td.out_h = td.out_w = 32;
    td.channels = 64;
    td.count = 2;
    td.inputs[0] = {tensor(volume(32, 32, 64), 14), 32, 32, FuseTransform::kIdentity, 0.6f};
    td.inputs[1] = {tensor(volume(16, 16, 64), 15), 16, 16, FuseTransform::kUpsample2x, 0.4f};
    td.activation = Activation::kSwish;
    float* y = tensor(volume(32, 32, 64), 16);
    cases.push_back({"weighted_sum/32x32x64_2in_upsample",
                     (volume(32, 32, 64) * 2 + volume(16, 16, 64)) * sizeof(float),
                     [=](const KernelTable& t) { t.weighted_sum(td, y, 0, 32); }});
    egp::kernels::WeightedSumParams bu{};
    bu.out_h = bu.out_w = 32;
    bu.channels = 64;
    bu.count = 3;
    bu.inputs[0] = {tensor(volume(32, 32, 64), 17), 32, 32, FuseTransform::kIdentity, 0.3f};
    bu.inputs[1] = {tensor(volume(32, 32, 64), 18), 32, 32, FuseTransform::kIdentity, 0.3f};
    bu.inputs[2] = {tensor(volume(64, 64, 64), 19), 64, 64, FuseTransform::kMaxPool3x3s2, 0.4f};
    bu.activation = Activation::kSwish;
    cases.push_back({"weighted_sum/32x32x64_3in_maxpool",
                     (volume(32, 32, 64) * 3 + volume(64, 64, 64)) * sizeof(float),
                     [=](const KernelTable& t) { t.weighted_sum(bu, y, 0, 32); }});
  }
  return cases;
}

// Forwards to the console and keeps the CPU time of every benchmark (the median when repeated) for
// the ratio table. CPU time: on a shared machine the wall time also counts waits for a core.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const double seconds = r.GetAdjustedCPUTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
      if (r.run_type == Run::RT_Iteration) {
        if (medians_.count(r.run_name.str()) == 0) seconds_[r.run_name.str()] = seconds;
      } else if (r.aggregate_name == "median") {  // with --benchmark_repetitions
        seconds_[r.run_name.str()] = seconds;
        medians_[r.run_name.str()] = true;
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  const std::map<std::string, double>& seconds() const { return seconds_; }

 private:
  std::map<std::string, double> seconds_;
  std::map<std::string, bool> medians_;
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<const KernelTable*> tables = {&egp::kernels::reference_kernel_table()};
  for (egp::kernels::Isa isa : egp::kernels::kAllIsas) {
    if (egp::kernels::isa_available(isa)) tables.push_back(&egp::kernels::kernel_table(isa));
  }
  const std::vector<Case> cases = make_cases();
  for (const Case& c : cases) {
    for (const KernelTable* t : tables) {
      const std::string name = c.name + "/" + t->name;
      benchmark::RegisterBenchmark(name.c_str(), [&c, t](benchmark::State& state) {
        for (auto _ : state) {
          c.run(*t);
          benchmark::ClobberMemory();
        }
        state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(c.bytes));
      })->Unit(benchmark::kMicrosecond);
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);

  // Ratio table: time(ref) / time(variant), and the variant's GB/s.
  std::printf("\n%-36s %10s", "kernel/shape", "ref us");
  for (size_t i = 1; i < tables.size(); ++i) std::printf(" %19s", tables[i]->name);
  std::printf("\n");
  for (const Case& c : cases) {
    const auto ref = reporter.seconds().find(c.name + "/ref");
    if (ref == reporter.seconds().end()) continue;
    std::printf("%-36s %10.1f", c.name.c_str(), ref->second * 1e6);
    for (size_t i = 1; i < tables.size(); ++i) {
      const auto it = reporter.seconds().find(c.name + "/" + tables[i]->name);
      if (it == reporter.seconds().end()) {
        std::printf(" %19s", "-");
      } else {
        std::printf("   x%5.1f %5.1fGB/s", ref->second / it->second, static_cast<double>(c.bytes) / it->second * 1e-9);
      }
    }
    std::printf("\n");
  }
  std::printf("(x = ref CPU time / variant CPU time, single thread; GB/s counts each tensor read or written once)\n");
  benchmark::Shutdown();
  return 0;
}

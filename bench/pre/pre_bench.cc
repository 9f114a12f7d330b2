// Pre-processing of one camera frame into the 256x256 network input, at 1 thread: the one-pass
// Preprocessor against the OpenCV twin (full-frame cvtColor, crop, convertTo, resize, normalize)
// on the same frame, with the twin/ours ratio printed at the end of the run.
//   egp_pre_bench [--benchmark_filter=NV12] [--benchmark_repetitions=5]
// Target: <= 0.5 ms for an 896x504 NV12 frame.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <utility>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "platform/pre/frame.h"
#include "platform/pre/preprocess.h"
#include "platform/pre/preprocess_ref_opencv.h"

namespace {

using egp::PixelFormat;

constexpr int kWidth = 896, kHeight = 504, kInput = 256;

struct Bench {
  std::vector<uint8_t> pixels;
  egp::Frame frame;
  std::vector<float> out = std::vector<float>(3 * kInput * kInput);
};

Bench make(PixelFormat format) {
  Bench b;
  size_t bytes = 0;
  (void)egp::contiguous_frame_bytes(format, kWidth, kHeight, 0, &bytes);
  b.pixels.resize(bytes);
  std::mt19937 rng(7);
  for (auto& p : b.pixels) p = static_cast<uint8_t>(rng());
  (void)egp::make_frame(format, kWidth, kHeight, 0, b.pixels.data(), b.pixels.size(), &b.frame);
  return b;
}

// crop 367: the focal-matched crop of the HL2 PV camera; 256: native; 504: full height.
void BM_Ours(benchmark::State& state, PixelFormat format) {
  Bench b = make(format);
  const egp::CropRect crop = egp::centre_crop(kWidth, kHeight, static_cast<int>(state.range(0)));
  egp::Preprocessor pre;
  for (auto _ : state) {
    egp::Status st = pre.run(b.frame, crop, kInput, b.out.data());
    if (!st.ok()) state.SkipWithError(st.message().c_str());
    benchmark::DoNotOptimize(b.out.data());
    benchmark::ClobberMemory();
  }
}

void BM_OpenCvTwin(benchmark::State& state, PixelFormat format) {
  cv::setNumThreads(1);
  Bench b = make(format);
  const egp::CropRect crop = egp::centre_crop(kWidth, kHeight, static_cast<int>(state.range(0)));
  auto scratch = egp::make_opencv_scratch();  // reused: the twin's buffers are allocated once
  for (auto _ : state) {
    egp::Status st = egp::preprocess_ref_opencv(b.frame, crop, kInput, egp::Normalization(), b.out.data(), scratch.get());
    if (!st.ok()) state.SkipWithError(st.message().c_str());
    benchmark::DoNotOptimize(b.out.data());
    benchmark::ClobberMemory();
  }
}

#define EGP_PRE_BENCH(fmt)                                                                                    \
  BENCHMARK_CAPTURE(BM_Ours, fmt, PixelFormat::k##fmt)->Arg(367)->Arg(256)->Arg(504)->Unit(benchmark::kMillisecond); \
  BENCHMARK_CAPTURE(BM_OpenCvTwin, fmt, PixelFormat::k##fmt)->Arg(367)->Arg(256)->Arg(504)->Unit(benchmark::kMillisecond);

EGP_PRE_BENCH(Nv12)
EGP_PRE_BENCH(I420)
EGP_PRE_BENCH(Bgra8)
EGP_PRE_BENCH(Bgr8)

// Console output plus, at the end, twin time / our time for each matching pair.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    // Single runs by name; with --benchmark_repetitions the median aggregate (reported last) wins.
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      if (r.run_type == Run::RT_Iteration) {
        times_[r.run_name.str()] = {r.GetAdjustedRealTime(), r.GetAdjustedCPUTime()};
      } else if (r.aggregate_name == "median") {
        times_[r.run_name.str()] = {r.GetAdjustedRealTime(), r.GetAdjustedCPUTime()};
      }
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\nOpenCV twin / Preprocessor (same frame, 1 thread; real and CPU time in ms):\n");
    for (const auto& [name, ours] : times_) {
      if (name.rfind("BM_Ours/", 0) != 0) continue;
      const std::string twin = "BM_OpenCvTwin/" + name.substr(8);
      auto it = times_.find(twin);
      if (it == times_.end() || ours.first <= 0 || ours.second <= 0) continue;
      std::printf("  %-14s ours %7.3f real %7.3f cpu   twin %7.3f real %7.3f cpu   twin/ours %4.1fx real %4.1fx cpu\n",
                  name.substr(8).c_str(), ours.first, ours.second, it->second.first, it->second.second,
                  it->second.first / ours.first, it->second.second / ours.second);
    }
  }

 private:
  std::map<std::string, std::pair<double, double>> times_;  // real, cpu (ms)
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}

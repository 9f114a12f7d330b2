// How XNNPACK's own convolution operators scale from 1 thread to N, outside our runtime: one
// operator of each of the network's main shapes (fp32, 256 input), warm, timed in alternated
// batches on the caller's thread and on an N-thread pool. The ratio per shape is the floor our
// frame's N/1 ratio sits on: a frame is ~95% these operators. --cold evicts the caches before
// every run (64 MB written on the pool, untimed), as in a frame, where each operator's weights
// and input come from L3 or memory.
//
//   egp_xnn_op_scaling_bench [--threads N] [--rounds R] [--cold]
#include <pthreadpool.h>
#include <xnnpack.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

namespace {

struct ConvShape {
  const char* where;
  int in_h, in_c, out_c, kernel, stride;
  bool depthwise;
};

// The frame's heaviest operators by kind (bench --profile at 256).
const ConvShape kShapes[] = {
    {"stem 3x3/2", 256, 3, 32, 3, 2, false},
    {"block 2 expand", 128, 16, 96, 1, 1, false},
    {"block 2 depthwise", 128, 96, 96, 3, 2, true},
    {"block 3 expand", 64, 24, 144, 1, 1, false},
    {"block 4 depthwise", 32, 240, 240, 5, 1, true},
    {"block 5 expand", 16, 112, 672, 1, 1, false},
    {"block 6 expand", 8, 192, 1152, 1, 1, false},
    {"block 7 project", 8, 1152, 320, 1, 1, false},
    {"head 1x1 at 16", 16, 64, 64, 1, 1, false},
};

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Written between cold runs: larger than this machine's and the A75's last-level caches.
constexpr size_t kEvictBytes = 64u << 20;
constexpr size_t kEvictChunk = 1u << 20;

struct Eviction {
  std::vector<char> bytes = std::vector<char>(kEvictBytes);
  pthreadpool_t pool = nullptr;  // on the pool, so its workers are still spinning when timing starts
  static void chunk(void* self, size_t c) {
    auto* e = static_cast<Eviction*>(self);
    for (size_t i = c * kEvictChunk; i < (c + 1) * kEvictChunk; i += 64) ++e->bytes[i];
  }
  void run() { pthreadpool_parallelize_1d(pool, chunk, this, kEvictBytes / kEvictChunk, 0); }
};

// Microseconds per run of `op` over `runs` runs; with `evict`, each run alone after an eviction.
double time_runs(xnn_operator_t op, pthreadpool_t pool, int runs, Eviction* evict = nullptr) {
  if (!evict) {
    const auto start = Clock::now();
    for (int i = 0; i < runs; ++i) xnn_run_operator(op, pool);
    return std::chrono::duration<double, std::micro>(Clock::now() - start).count() / runs;
  }
  double total = 0;
  for (int i = 0; i < runs; ++i) {
    evict->run();
    const auto start = Clock::now();
    xnn_run_operator(op, pool);
    total += std::chrono::duration<double, std::micro>(Clock::now() - start).count();
  }
  return total / runs;
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 2, rounds = 7;
  bool cold = false, usage = false;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (!std::strcmp(argv[i], "--cold")) {
      cold = true;
    } else if (!std::strcmp(argv[i], "--threads") && has_value) {
      threads = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--rounds") && has_value) {
      rounds = std::atoi(argv[++i]);
    } else {
      usage = true;
    }
  }
  if (usage || threads < 2 || rounds < 1) {
    std::fprintf(stderr, "usage: egp_xnn_op_scaling_bench [--threads N >= 2] [--rounds R >= 1] [--cold]\n");
    return 2;
  }
  if (xnn_initialize(nullptr) != xnn_status_success) {
    std::fprintf(stderr, "xnn_initialize failed\n");
    return 1;
  }
  pthreadpool_t pool = pthreadpool_create(static_cast<size_t>(threads));
  if (!pool) {
    std::fprintf(stderr, "cannot create a pool of %d threads\n", threads);
    return 1;
  }
  Eviction eviction;
  eviction.pool = pool;
  Eviction* evict = cold ? &eviction : nullptr;
  const float inf = std::numeric_limits<float>::infinity();
  std::printf("%-20s %-22s %10s %10s %8s\n", "operator", "shape", "1T us", "NT us", "NT/1T");
  double total_one = 0, total_many = 0;
  for (const ConvShape& s : kShapes) {
    const int out_h = (s.in_h + s.stride - 1) / s.stride;
    const int pad_total = std::max((out_h - 1) * s.stride + s.kernel - s.in_h, 0);
    const auto before = static_cast<uint32_t>(pad_total / 2), after = static_cast<uint32_t>(pad_total - pad_total / 2);
    const size_t groups = s.depthwise ? static_cast<size_t>(s.in_c) : 1;
    const size_t weight_count = static_cast<size_t>(s.kernel * s.kernel) * static_cast<size_t>(s.out_c) *
                                (s.depthwise ? 1 : static_cast<size_t>(s.in_c));
    std::vector<float> input(static_cast<size_t>(s.in_h) * s.in_h * s.in_c, 0.25f);
    std::vector<float> output(static_cast<size_t>(out_h) * out_h * s.out_c);
    std::vector<float> weights(weight_count, 0.01f), bias(static_cast<size_t>(s.out_c), 0.1f);
    xnn_operator_t op = nullptr;
    const auto k = static_cast<uint32_t>(s.kernel), st = static_cast<uint32_t>(s.stride);
    if (xnn_create_convolution2d_nhwc_f32(before, after, after, before, k, k, st, st, 1, 1, static_cast<uint32_t>(groups),
                                          static_cast<size_t>(s.in_c) / groups, static_cast<size_t>(s.out_c) / groups,
                                          static_cast<size_t>(s.in_c), static_cast<size_t>(s.out_c), weights.data(), bias.data(),
                                          -inf, inf, s.depthwise ? XNN_FLAG_DEPTHWISE_CONVOLUTION : 0, &op) != xnn_status_success ||
        xnn_setup_convolution2d_nhwc_f32(op, 1, static_cast<size_t>(s.in_h), static_cast<size_t>(s.in_h), input.data(),
                                         output.data(), pool) != xnn_status_success) {
      std::fprintf(stderr, "creating the %s operator failed\n", s.where);
      return 1;
    }
    // About 20 ms of runs per batch (warm), alternated, so both counts see the same load.
    const double warm = time_runs(op, nullptr, 5);
    const int runs = cold ? 20 : std::max(5, static_cast<int>(20000.0 / std::max(warm, 1.0)));
    time_runs(op, pool, runs / 4 + 1);
    std::vector<double> one, many;
    for (int r = 0; r < rounds; ++r) {
      one.push_back(time_runs(op, nullptr, runs, evict));
      many.push_back(time_runs(op, pool, runs, evict));
    }
    xnn_delete_operator(op);
    const double o = median(one), m = median(many);
    total_one += o;
    total_many += m;
    char shape[64];
    std::snprintf(shape, sizeof shape, "%dx%dx%d->%d k%d/%d%s", s.in_h, s.in_h, s.in_c, s.out_c, s.kernel, s.stride,
                  s.depthwise ? " dw" : "");
    std::printf("%-20s %-22s %10.1f %10.1f %8.3f\n", s.where, shape, o, m, m / o);
  }
  std::printf("%-20s %-22s %10.1f %10.1f %8.3f  (threads %d, %d alternated rounds, medians, %s caches)\n", "sum", "",
              total_one, total_many, total_many / total_one, threads, rounds, cold ? "cold" : "warm");
  pthreadpool_destroy(pool);
  return 0;
}

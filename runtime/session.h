// Session: a prepared model ready to run frame after frame (phases 2 and 3 of 3).
//
// Session::create plans the arena once, creates every operator (XNNPACK packs its weights then)
// and the thread pool. run() executes the op list into that arena: it never allocates and
// never logs. The model must outlive the session. One session runs one frame at a time; use
// one session per thread for concurrency.
#pragma once

#include <pthreadpool.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/status.h"
#include "runtime/model.h"
#include "runtime/op_schedule.h"
#include "runtime/precision.h"
#include "runtime/thread_choice.h"

namespace egp {

class PreparedOp;
class HalfBoundary;
struct ArenaPlan;

inline constexpr int kMaxSessionThreads = 64;

struct SessionOptions {
  // 1 = run on the caller's thread; 0 = one per available core (core_count.h). More threads
  // than available cores are capped at that count.
  int threads = 1;
  // With more than one thread: run each frame on whichever of 1, threads - 1 and threads has been
  // fastest lately (thread_choice.h), so a core taken by someone else does not stall every op.
  // false pins every frame to `threads` (to measure a fixed count).
  bool adapt_threads = true;
  // For measurement only: frames alternate between `threads` and 1 (overrides adapt_threads), so
  // a benchmark times both counts through the same changes of the machine's load.
  bool alternate_threads = false;
  std::vector<std::string> outputs;  // graph outputs to compute; empty = all
  bool profile = false;              // record the time of every op, count the plan's cross-thread writes
  Precision precision = Precision::kAuto;  // see runtime/precision.h
};

struct TensorView {
  std::string name;
  std::vector<int64_t> shape;       // runtime shape (NHWC for 4-D)
  std::vector<int64_t> onnx_shape;  // as exported (NCHW for feat*)
  float* data = nullptr;
  size_t elements = 0;
};

struct OpTiming {
  std::string type;  // egp op type, e.g. "Conv2D"
  double total_ms = 0;
  uint64_t calls = 0;
};

// The pool size a request for `requested` threads gets (see SessionOptions::threads).
int effective_threads(int requested);

class Session {
 public:
  static Status create(const Model& model, const SessionOptions& options, std::unique_ptr<Session>* out);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // The single graph input, NHWC float [1,H,W,3], living in the arena: write it, then run().
  const TensorView& input() const { return input_; }
  // Copies an NHWC input in and runs. `elements` must match input().elements.
  Status run(const float* nhwc_input, size_t elements);
  // Runs on whatever input() holds. A NaN or Inf anywhere in the input is an error (kInvalidArgument,
  // naming how many and where the first is): XNNPACK's clamps would turn it into finite numbers.
  Status run();

  size_t output_count() const { return outputs_.size(); }
  // Outputs that were not requested in SessionOptions::outputs hold stale data.
  const TensorView& output(size_t i) const { return outputs_[i]; }
  // Index of the output with this ONNX name, or -1.
  int find_output(const std::string& name) const;

  // The tensors' arena plus the scratch block ops share while they run (fp16 sessions' output
  // convolutions): all the activation memory the session holds.
  size_t arena_bytes() const { return arena_bytes_ + scratch_bytes_; }
  size_t packed_weight_bytes() const { return packed_weight_bytes_; }
  size_t enabled_op_count() const { return ops_.size(); }
  // The most threads it runs on: SessionOptions::threads after effective_threads().
  int threads() const { return threads_; }
  // What it computes in: SessionOptions::precision after resolve_precision() (kFp32 or kFp16).
  Precision precision() const { return precision_; }
  // The thread counts frames may run on, and how many frames ran on each.
  const ThreadChoice& thread_choice() const { return thread_choice_; }
  // The thread count the last run() used (0 before the first).
  int last_run_threads() const { return last_run_threads_; }
  // Frames on a count other than the current one that were clearly losing and finished on the
  // caller's thread (ThreadChoice::should_abandon).
  uint64_t abandoned_frames() const { return abandoned_frames_; }
  // Per op type, summed over runs since create; empty unless SessionOptions::profile.
  std::vector<OpTiming> profile() const;
  // Bytes a frame's threads write over bytes another thread wrote last, under the arena's plan
  // (writer_aware_planner.h) and under the size-ordered plan it replaces; counted only with
  // SessionOptions::profile, 0 on one thread.
  size_t cross_thread_write_bytes() const { return cross_thread_write_bytes_; }
  size_t cross_thread_write_bytes_by_size() const { return cross_thread_write_bytes_by_size_; }
  // The ops that run as chains side by side (op_schedule.h), and how many chains; 0 on one thread.
  size_t chained_ops() const;
  size_t chains() const;
  // Parallel regions (pool calls, each ending at a barrier) per frame, averaged over the runs
  // since create; 0 on one thread. Where a busy core stalls a multi-threaded frame.
  double parallel_regions_per_frame() const { return runs_ ? static_cast<double>(parallel_regions_) / static_cast<double>(runs_) : 0.0; }

 private:
  Session() = default;
  // The steps of create(), in order.
  Status create_pools(const SessionOptions& options);
  // The arena as planned; *tensor_data holds every tensor's address in it (nullptr when not
  // stored), *io_data the fp32 input's and outputs' (an fp16 session's are HalfBoundary's).
  Status allocate_arena(const ArenaPlan& plan, pthreadpool_t pool, std::vector<float*>* tensor_data,
                        std::vector<float*>* io_data);
  Status prepare_ops(const ArenaPlan& plan, const std::vector<float*>& tensor_data, pthreadpool_t pool);
  // The schedule's steps over the prepared ops, and each step's share of the frame's cost.
  void take_steps(const ArenaPlan& plan);
  Status allocate_scratch(pthreadpool_t pool);
  void bind_input_and_outputs(const std::vector<float*>& io_data);

  Status run_op(uint32_t op, pthreadpool_t pool);
  Status run_chains(const OpStep& step, pthreadpool_t pool);
  static void run_chain(void* session, size_t chain);

  const Model* model_ = nullptr;
  int threads_ = 1;
  Precision precision_ = Precision::kFp32;
  ThreadChoice thread_choice_{1, false};
  // One pool per candidate of thread_choice_ (nullptr for 1: the caller's thread).
  std::array<pthreadpool_t, ThreadChoice::kMaxCandidates> pools_{};
  float* arena_ = nullptr;
  size_t arena_bytes_ = 0;
  size_t cross_thread_write_bytes_ = 0, cross_thread_write_bytes_by_size_ = 0;
  void* scratch_ = nullptr;  // shared by the ops that ask for one (PreparedOp::scratch_bytes)
  size_t scratch_bytes_ = 0;
  size_t packed_weight_bytes_ = 0;
  std::vector<std::unique_ptr<PreparedOp>> ops_;
  std::unique_ptr<HalfBoundary> half_boundary_;  // an fp16 session's fp32 input and outputs
  std::vector<int> op_type_;  // fb::OpParams of each prepared op
  // The schedule's steps, with indices into ops_ instead of graph op indices.
  std::vector<OpStep> steps_;
  // How far along a frame is after each step, for ThreadChoice::should_abandon: the share of the
  // frame's time the last whole frame on the current count had taken by then (cost_share_after_step_,
  // from op_cost.h, until there is one). Preallocated per step.
  std::vector<double> cost_share_after_step_;
  std::vector<double> reference_ms_after_step_, frame_ms_after_step_;
  double reference_frame_ms_ = 0;
  // The step of chains being run, and each chain's result.
  const OpStep* running_step_ = nullptr;
  std::vector<Status> chain_status_;
  TensorView input_;
  std::vector<TensorView> outputs_;
  bool profile_ = false;
  std::vector<double> op_ms_;  // per prepared op, preallocated
  uint64_t runs_ = 0;
  int last_run_threads_ = 0;
  uint64_t abandoned_frames_ = 0;
  uint64_t parallel_regions_ = 0;
};

}  // namespace egp

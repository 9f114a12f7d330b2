// AsyncPoseEngine: a PoseEngine on a worker thread that always runs on the newest frame.
//
// The render loop calls submit() every frame. submit() validates the frame, copies it into the
// producer's own slot (one of three preallocated slots; a slot's buffer grows only when a larger
// frame arrives, so there is no allocation per frame after warm-up), then swaps that slot with
// the "pending" one under a mutex that is only ever held for a few instructions — never across a
// copy or an inference — and wakes the worker. It never waits for the worker. If the previous
// pending frame had not been picked up yet it is dropped (latest frame wins) and counted.
// The worker takes the pending slot, runs PoseEngine::estimate on it and publishes the result,
// tagged with the frame's submit id and timestamp. latest_result() returns the newest result.
//
// Thread-safety: submit() is for one producer thread at a time (a second concurrent caller gets
// an error, it is not queued). Everything else may be called from any thread. estimate() and the
// set_*() calls share the engine with the worker: they wait for the frame in progress, if any,
// and for calls that came before them, never for frames the worker starts after they arrive.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "platform/engine/pose_engine.h"
#include "platform/engine/ticket_mutex.h"

namespace egp {

struct AsyncStats {
  uint64_t submitted = 0;  // accepted by submit()
  uint64_t processed = 0;  // results published
  uint64_t dropped = 0;    // overwritten before the worker picked them up
  uint64_t failed = 0;     // estimate() returned an error (see last_error())
};

class AsyncPoseEngine {
 public:
  explicit AsyncPoseEngine(std::unique_ptr<PoseEngine> engine);
  ~AsyncPoseEngine();  // stops and joins the worker; a frame in progress finishes first
  AsyncPoseEngine(const AsyncPoseEngine&) = delete;
  AsyncPoseEngine& operator=(const AsyncPoseEngine&) = delete;

  // Queues a copy of the frame for the worker (started on the first call). Fails only for an
  // invalid frame or a concurrent submit() (then *busy_out is set); the frame id is written to
  // frame_id_out if given.
  Status submit(const Frame& frame, uint64_t* frame_id_out = nullptr, bool* busy_out = nullptr);
  // The newest result; false until the first frame has been processed.
  bool latest_result(PoseResult* out) const;
  // Waits until a result for a frame with id >= min_frame_id exists (true) or the timeout.
  bool wait_for_result(uint64_t min_frame_id, int timeout_ms, PoseResult* out) const;
  // Waits until no frame is pending or in progress (true) or the timeout.
  bool wait_idle(int timeout_ms) const;
  AsyncStats stats() const;
  // The error of the most recent failed frame on the worker (ok when none failed).
  Status last_error() const;

  // Synchronous use of the same engine, serialized with the worker.
  Status estimate(const Frame& frame, PoseResult* out);
  Status set_options(const EngineOptions& options);
  Status set_camera(const CameraIntrinsics& camera);
  Status set_original_camera(const CameraParams& params);
  void reset();
  EngineOptions options() const;
  int input_size() const { return input_size_; }

 private:
  struct Slot {
    std::vector<uint8_t> pixels;
    Frame frame;
    uint64_t frame_id = 0;
  };
  static void copy_into(const Frame& frame, Slot* slot);
  void worker_loop();

  std::unique_ptr<PoseEngine> engine_;
  const int input_size_;
  // The engine: held by the worker per frame, by estimate/set_*; served in arrival order, so a
  // call waits for the frame in progress (and the calls queued before it), not for later frames.
  mutable TicketMutex engine_mutex_;

  Slot slots_[3];
  int producer_slot_ = 0;  // owned by the producer (outside the lock)
  std::atomic<bool> in_submit_{false};
  uint64_t next_frame_id_ = 0;  // producer only

  mutable std::mutex handoff_mutex_;  // guards everything below until results
  mutable std::condition_variable wake_;       // worker: a frame is pending, or stop
  mutable std::condition_variable idle_;       // waiters: nothing pending or in progress
  int pending_slot_ = 1;
  int worker_slot_ = 2;
  bool has_pending_ = false;
  bool busy_ = false;
  bool stop_ = false;
  uint64_t submitted_ = 0, dropped_ = 0;
  std::thread worker_;

  mutable std::mutex result_mutex_;
  mutable std::condition_variable result_ready_;
  PoseResult latest_;
  bool has_result_ = false;
  uint64_t processed_ = 0, failed_ = 0;
  Status last_error_;
};

}  // namespace egp

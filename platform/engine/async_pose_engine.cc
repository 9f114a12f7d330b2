#include "platform/engine/async_pose_engine.h"

#include <algorithm>
#include <chrono>
#include <cstring>

namespace egp {

AsyncPoseEngine::AsyncPoseEngine(std::unique_ptr<PoseEngine> engine)
    : engine_(std::move(engine)), input_size_(engine_ ? engine_->input_size() : 0) {}

AsyncPoseEngine::~AsyncPoseEngine() {
  {
    std::lock_guard<std::mutex> lock(handoff_mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void AsyncPoseEngine::copy_into(const Frame& frame, Slot* slot) {
  // Packed planes back to back, each with its minimal stride.
  size_t total = 0;
  const int planes = plane_count(frame.format);
  size_t offsets[3] = {};
  for (int p = 0; p < planes; ++p) {
    offsets[p] = total;
    total += plane_row_bytes(frame.format, frame.width, p) * static_cast<size_t>(plane_rows(frame.format, frame.height, p));
  }
  if (slot->pixels.size() < total) slot->pixels.resize(total);  // grows only; no allocation once warm
  Frame f;
  f.format = frame.format;
  f.width = frame.width;
  f.height = frame.height;
  f.timestamp_ns = frame.timestamp_ns;
  for (int p = 0; p < planes; ++p) {
    const size_t row = plane_row_bytes(frame.format, frame.width, p);
    const int rows = plane_rows(frame.format, frame.height, p);
    uint8_t* dst = slot->pixels.data() + offsets[p];
    const uint8_t* src = frame.planes[p];
    if (static_cast<size_t>(frame.strides[p]) == row) {
      std::memcpy(dst, src, row * static_cast<size_t>(rows));
    } else {
      for (int y = 0; y < rows; ++y) std::memcpy(dst + row * static_cast<size_t>(y), src + static_cast<size_t>(frame.strides[p]) * y, row);
    }
    f.planes[p] = dst;
    f.strides[p] = static_cast<int>(row);
    f.plane_bytes[p] = row * static_cast<size_t>(rows);
  }
  slot->frame = f;
}

Status AsyncPoseEngine::submit(const Frame& frame, uint64_t* frame_id_out, bool* busy_out) {
  if (busy_out) *busy_out = false;
  if (!engine_) return invalid_argument("the async engine has no engine");
  if (in_submit_.exchange(true, std::memory_order_acquire)) {
    if (busy_out) *busy_out = true;
    return invalid_argument("submit() was called from two threads at once; use one producer thread");
  }
  struct Release {
    std::atomic<bool>& flag;
    ~Release() { flag.store(false, std::memory_order_release); }
  } release{in_submit_};

  EGP_RETURN_IF_ERROR(check_frame(frame));
  Slot& slot = slots_[producer_slot_];
  copy_into(frame, &slot);
  slot.frame_id = ++next_frame_id_;
  if (frame_id_out) *frame_id_out = slot.frame_id;
  {
    std::lock_guard<std::mutex> lock(handoff_mutex_);
    std::swap(producer_slot_, pending_slot_);
    if (has_pending_) ++dropped_;
    has_pending_ = true;
    ++submitted_;
    if (!worker_.joinable()) worker_ = std::thread(&AsyncPoseEngine::worker_loop, this);
  }
  wake_.notify_one();
  return Status();
}

void AsyncPoseEngine::worker_loop() {
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(handoff_mutex_);
      wake_.wait(lock, [this] { return stop_ || has_pending_; });
      if (stop_) return;
      std::swap(pending_slot_, worker_slot_);
      has_pending_ = false;
      busy_ = true;
    }
    const Slot& slot = slots_[worker_slot_];
    PoseResult result;
    Status st;
    {
      std::lock_guard<TicketMutex> lock(engine_mutex_);
      st = engine_->estimate(slot.frame, &result);
    }
    result.frame_id = slot.frame_id;
    result.timestamp_ns = slot.frame.timestamp_ns;
    {
      std::lock_guard<std::mutex> lock(result_mutex_);
      if (st.ok()) {
        latest_ = result;
        has_result_ = true;
        ++processed_;
      } else {
        last_error_ = st;
        ++failed_;
      }
    }
    result_ready_.notify_all();
    {
      std::lock_guard<std::mutex> lock(handoff_mutex_);
      busy_ = false;
    }
    idle_.notify_all();
  }
}

bool AsyncPoseEngine::latest_result(PoseResult* out) const {
  std::lock_guard<std::mutex> lock(result_mutex_);
  if (!has_result_) return false;
  if (out) *out = latest_;
  return true;
}

bool AsyncPoseEngine::wait_for_result(uint64_t min_frame_id, int timeout_ms, PoseResult* out) const {
  std::unique_lock<std::mutex> lock(result_mutex_);
  const bool ok = result_ready_.wait_for(lock, std::chrono::milliseconds(std::max(0, timeout_ms)),
                                         [&] { return has_result_ && latest_.frame_id >= min_frame_id; });
  if (ok && out) *out = latest_;
  return ok;
}

bool AsyncPoseEngine::wait_idle(int timeout_ms) const {
  std::unique_lock<std::mutex> lock(handoff_mutex_);
  return idle_.wait_for(lock, std::chrono::milliseconds(std::max(0, timeout_ms)),
                        [this] { return !has_pending_ && !busy_; });
}

AsyncStats AsyncPoseEngine::stats() const {
  AsyncStats s;
  {
    std::lock_guard<std::mutex> lock(handoff_mutex_);
    s.submitted = submitted_;
    s.dropped = dropped_;
  }
  std::lock_guard<std::mutex> lock(result_mutex_);
  s.processed = processed_;
  s.failed = failed_;
  return s;
}

Status AsyncPoseEngine::last_error() const {
  std::lock_guard<std::mutex> lock(result_mutex_);
  return last_error_;
}

Status AsyncPoseEngine::estimate(const Frame& frame, PoseResult* out) {
  if (!engine_) return invalid_argument("the async engine has no engine");
  std::lock_guard<TicketMutex> lock(engine_mutex_);
  return engine_->estimate(frame, out);
}

Status AsyncPoseEngine::set_options(const EngineOptions& options) {
  if (!engine_) return invalid_argument("the async engine has no engine");
  std::lock_guard<TicketMutex> lock(engine_mutex_);
  return engine_->set_options(options);
}

Status AsyncPoseEngine::set_camera(const CameraIntrinsics& camera) {
  if (!engine_) return invalid_argument("the async engine has no engine");
  std::lock_guard<TicketMutex> lock(engine_mutex_);
  return engine_->set_camera(camera);
}

Status AsyncPoseEngine::set_original_camera(const CameraParams& params) {
  if (!engine_) return invalid_argument("the async engine has no engine");
  std::lock_guard<TicketMutex> lock(engine_mutex_);
  return engine_->set_original_camera(params);
}

void AsyncPoseEngine::reset() {
  if (!engine_) return;
  std::lock_guard<TicketMutex> lock(engine_mutex_);
  engine_->reset();
}

EngineOptions AsyncPoseEngine::options() const {
  if (!engine_) return EngineOptions();
  std::lock_guard<TicketMutex> lock(engine_mutex_);
  return engine_->options();
}

}  // namespace egp

// A first-come, first-served mutex. std::mutex lets the thread that just unlocked take the lock
// straight back, so the async worker, going from one frame to the next, could keep a
// configuration call waiting for many frames (6 s were seen with two producers). Here every
// lock() draws a ticket and is served in ticket order, so a caller waits at most for the
// holders that arrived before it. Meets BasicLockable (works with std::lock_guard).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace egp {

class TicketMutex {
 public:
  void lock() {
    std::unique_lock<std::mutex> guard(mutex_);
    const uint64_t ticket = next_ticket_++;
    turn_.wait(guard, [&] { return serving_ == ticket; });
  }
  void unlock() {
    {
      std::lock_guard<std::mutex> guard(mutex_);
      ++serving_;
    }
    turn_.notify_all();  // the waiter whose ticket is now served proceeds; the others wait on
  }

 private:
  std::mutex mutex_;
  std::condition_variable turn_;
  uint64_t next_ticket_ = 0;
  uint64_t serving_ = 0;
};

}  // namespace egp

// How many of a job's workers may run at once, changed while they run: work beside another thread's
// work takes what that one leaves (one core during decimation) and every core once it waits. An urgent
// turn goes before every ordinary one waiting: the level chain's own work beside decimation (measuring
// the levels) takes the core from the texture ladder, which only fills the time the chain leaves.
#pragma once

#include <condition_variable>
#include <mutex>

namespace texmesh {

class WorkerLimit {
 public:
  explicit WorkerLimit(int allowed) : allowed_(allowed) {}

  // Blocks until fewer than the allowed number of workers hold a turn (and, for an ordinary turn, no
  // urgent one waits), then takes one.
  void enter(bool urgent = false) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (urgent) ++urgent_waiting_;
    changed_.wait(lock, [&] { return active_ < allowed_ && (urgent || urgent_waiting_ == 0); });
    if (urgent) --urgent_waiting_;
    ++active_;
  }
  void leave() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --active_;
    }
    changed_.notify_all();  // urgent and ordinary waiters share the condition: wake the one that may go
  }
  // Whether an urgent worker waits for a turn (what a test waits for).
  bool urgent_waiting() {
    std::lock_guard<std::mutex> lock(mutex_);
    return urgent_waiting_ > 0;
  }
  void set(int allowed) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      allowed_ = allowed;
    }
    changed_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  int allowed_ = 1, active_ = 0, urgent_waiting_ = 0;
};

// One worker's turn, for as long as the scope lasts (none when the limit is null).
class WorkerTurn {
 public:
  explicit WorkerTurn(WorkerLimit* limit, bool urgent = false) : limit_(limit) {
    if (limit_) limit_->enter(urgent);
  }
  ~WorkerTurn() {
    if (limit_) limit_->leave();
  }
  WorkerTurn(const WorkerTurn&) = delete;
  WorkerTurn& operator=(const WorkerTurn&) = delete;

 private:
  WorkerLimit* limit_;
};

}  // namespace texmesh

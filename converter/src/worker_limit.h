// How many of a job's workers may run at once, changed while they run: work beside another thread's
// work takes what that one leaves (one core during decimation) and every core once it waits.
#pragma once

#include <condition_variable>
#include <mutex>

namespace texmesh {

class WorkerLimit {
 public:
  explicit WorkerLimit(int allowed) : allowed_(allowed) {}

  // Blocks until fewer than the allowed number of workers hold a turn, then takes one.
  void enter() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return active_ < allowed_; });
    ++active_;
  }
  void leave() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --active_;
    }
    changed_.notify_one();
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
  int allowed_ = 1, active_ = 0;
};

// One worker's turn, for as long as the scope lasts (none when the limit is null).
class WorkerTurn {
 public:
  explicit WorkerTurn(WorkerLimit* limit) : limit_(limit) {
    if (limit_) limit_->enter();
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

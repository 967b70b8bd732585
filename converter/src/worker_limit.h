// How many of a job's workers may run at once, changed while they run: work beside another thread's
// work takes what that one leaves (one core during decimation) and every core once it waits. An urgent
// turn goes before every ordinary one waiting: the level chain's own work beside decimation (measuring
// the levels) takes the core from the texture ladder, which only fills the time the chain leaves. A
// spare turn goes only to a core nobody else waits for: decimation's second worker uses a core that the
// measurement and the ladder leave idle, and never slows them.
#pragma once

#include <condition_variable>
#include <mutex>

namespace texmesh {

enum class Turn { Spare, Ordinary, Urgent };

class WorkerLimit {
 public:
  explicit WorkerLimit(int allowed) : allowed_(allowed) {}

  // Blocks until fewer than the allowed number of workers hold a turn and no turn that goes first waits
  // (urgent before ordinary before spare), then takes one.
  void enter(Turn kind = Turn::Ordinary) {
    std::unique_lock<std::mutex> lock(mutex_);
    int& waiting = waiting_[int(kind)];
    ++waiting;
    changed_.wait(lock, [&] {
      return active_ < allowed_ && (kind == Turn::Urgent || waiting_[int(Turn::Urgent)] == 0) &&
             (kind != Turn::Spare || waiting_[int(Turn::Ordinary)] == 0);
    });
    --waiting;
    ++active_;
  }
  void leave() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --active_;
    }
    changed_.notify_all();  // every kind of waiter shares the condition: wake the one that may go
  }
  // Whether a worker waits for a turn of this kind (what a test waits for).
  bool waiting(Turn kind) {
    std::lock_guard<std::mutex> lock(mutex_);
    return waiting_[int(kind)] > 0;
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
  int waiting_[3] = {0, 0, 0};  // by Turn
};

// One worker's turn, for as long as the scope lasts (none when the limit is null).
class WorkerTurn {
 public:
  explicit WorkerTurn(WorkerLimit* limit, Turn kind = Turn::Ordinary) : limit_(limit) {
    if (limit_) limit_->enter(kind);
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

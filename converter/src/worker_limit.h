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
    enter_unless(kind, [] { return false; });
  }
  // As enter(), but stops waiting once give_up() holds (checked at the start and at every wake()): then
  // false, and no turn is taken. A worker whose work has ended need not wait out the turns before it.
  template <typename GiveUp>
  bool enter_unless(Turn kind, GiveUp&& give_up) {
    std::unique_lock<std::mutex> lock(mutex_);
    int& waiting = waiting_[int(kind)];
    ++waiting;
    changed_.wait(lock, [&] {
      return give_up() || (active_ < allowed_ && (kind == Turn::Urgent || waiting_[int(Turn::Urgent)] == 0) &&
                           (kind != Turn::Spare || waiting_[int(Turn::Ordinary)] == 0));
    });
    --waiting;
    if (give_up()) {
      lock.unlock();
      changed_.notify_all();  // one fewer waiting: a turn it held back may go now
      return false;
    }
    ++active_;
    return true;
  }
  // Has every waiter look at its give_up() again.
  void wake() {
    { std::lock_guard<std::mutex> lock(mutex_); }
    changed_.notify_all();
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
  // A turn unless give_up() came first (WorkerLimit::enter_unless): then held() is false.
  template <typename GiveUp>
  WorkerTurn(WorkerLimit* limit, Turn kind, GiveUp&& give_up) : limit_(limit), held_(!limit || limit->enter_unless(kind, give_up)) {
    if (!held_) limit_ = nullptr;
  }
  bool held() const { return held_; }
  ~WorkerTurn() {
    if (limit_) limit_->leave();
  }
  WorkerTurn(const WorkerTurn&) = delete;
  WorkerTurn& operator=(const WorkerTurn&) = delete;

 private:
  WorkerLimit* limit_;
  bool held_ = true;
};

}  // namespace texmesh

// A loop of chunks that other threads can join while it runs. Its owner runs every chunk it gets to;
// a thread with nothing else to do calls help() and takes chunks of whatever loop is running, so work
// that was started on one core finishes on every core that becomes free (the level error measured beside
// decimation, which the other core joins when decimation ends). Which thread ran a chunk must not change
// what it computes.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>

namespace texmesh {

class WorkCrew {
 public:
  // Runs fn(begin, end) over [0, n) in chunks of `chunk`, on this thread and on any thread in help();
  // returns when every chunk has ended. One loop at a time; fn must not throw.
  template <typename Fn>
  void run(std::size_t n, std::size_t chunk, Fn&& fn) {
    const std::function<void(std::size_t, std::size_t)> body = [&fn](std::size_t b, std::size_t e) { fn(b, e); };
    Loop loop{&body, n, std::max<std::size_t>(1, chunk), {0}, {false}};
    {
      std::lock_guard<std::mutex> guard(lock_);
      current_ = &loop;
    }
    changed_.notify_all();
    run_chunks(loop);
    std::unique_lock<std::mutex> guard(lock_);
    current_ = nullptr;  // no helper comes in any more; those inside finish their chunk
    changed_.notify_all();
    changed_.wait(guard, [&] { return helpers_inside_ == 0; });
  }

  // Runs chunks of the running loop until it has none left; with no loop open, waits up to `patience`
  // for one. False once the crew is closed: there will be no more work.
  bool help(std::chrono::milliseconds patience) {
    std::unique_lock<std::mutex> guard(lock_);
    changed_.wait_for(guard, patience, [&] { return loop_open() || closed_; });
    if (!loop_open()) return !closed_;
    Loop& loop = *current_;
    ++helpers_inside_;
    guard.unlock();
    run_chunks(loop);
    guard.lock();
    --helpers_inside_;
    changed_.notify_all();
    return true;
  }

  // Waits up to `patience` for a loop with chunks left to take; false once the crew is closed. (A helper
  // that must first get a turn of its core waits here without one.)
  bool wait_for_loop(std::chrono::milliseconds patience) {
    std::unique_lock<std::mutex> guard(lock_);
    changed_.wait_for(guard, patience, [&] { return loop_open() || closed_; });
    return !closed_;
  }

  // No more loops: every help() returns false from now on.
  void close() {
    {
      std::lock_guard<std::mutex> guard(lock_);
      closed_ = true;
    }
    changed_.notify_all();
  }

 private:
  struct Loop {
    const std::function<void(std::size_t, std::size_t)>* body;
    std::size_t n, chunk;
    std::atomic<std::size_t> next;
    std::atomic<bool> exhausted;  // every chunk is taken: helpers wait for the next loop
  };

  // A loop runs with chunks left to take (under lock_).
  bool loop_open() const { return current_ && !current_->exhausted.load(std::memory_order_relaxed); }

  static void run_chunks(Loop& loop) {
    for (;;) {
      const std::size_t b = loop.next.fetch_add(loop.chunk, std::memory_order_relaxed);
      if (b >= loop.n) {
        loop.exhausted.store(true, std::memory_order_relaxed);
        return;
      }
      (*loop.body)(b, std::min(loop.n, b + loop.chunk));
    }
  }

  std::mutex lock_;
  std::condition_variable changed_;
  Loop* current_ = nullptr;
  std::size_t helpers_inside_ = 0;
  bool closed_ = false;
};

}  // namespace texmesh

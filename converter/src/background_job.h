// One piece of work on a thread of its own, waited for while the caller's Progress can still say stop,
// its exception handed back to the caller. Joined when it goes out of scope.
#pragma once

#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

#include "texmesh/progress.h"

namespace texmesh {

class BackgroundJob {
 public:
  BackgroundJob() = default;
  BackgroundJob(const BackgroundJob&) = delete;
  BackgroundJob& operator=(const BackgroundJob&) = delete;
  ~BackgroundJob() {
    if (thread_.joinable()) thread_.join();
  }

  void start(std::function<void()> work) {
    started_ = true;
    thread_ = std::thread([this, work = std::move(work)] {
      try {
        work();
      } catch (...) {
        failure_ = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
      finished_.notify_all();
    });
  }
  bool started() const { return started_; }

  // Until the work has ended, asking `progress` every tenth of a second (its advance throws when the
  // user asked to stop).
  void wait(Progress& progress) {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!finished_.wait_for(lock, std::chrono::milliseconds(100), [&] { return done_; })) {
      lock.unlock();
      progress.advance(0);
      lock.lock();
    }
    lock.unlock();
    thread_.join();
  }
  // After wait: the work's exception, if it threw one.
  void rethrow_failure() const {
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  bool started_ = false;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable finished_;
  bool done_ = false;
  std::exception_ptr failure_;
};

}  // namespace texmesh

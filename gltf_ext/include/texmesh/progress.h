// Progress reporting for long steps: libraries report, the CLI decides whether and how to show it.
#pragma once

#include <atomic>
#include <cstdint>
#include <string_view>

namespace texmesh {

class Progress {
 public:
  virtual ~Progress() = default;
  // A new step begins; `total` work units (0 = unknown).
  virtual void begin(std::string_view step, std::uint64_t total) = 0;
  // `done` of the step's units are complete. Throws Cancelled when the user asked to stop.
  virtual void advance(std::uint64_t done) = 0;
  // The step begun last is over (also after an exception, when the caller unwinds through it).
  virtual void end() = 0;
  // A one-line notice for the user (a dropped alpha channel, an ignored statement).
  virtual void notice(std::string_view message) = 0;
  // A step that ran on another thread, beside this one's steps, and took `seconds` (for a table of
  // times; by default nothing is shown).
  virtual void step_beside(std::string_view step, double seconds) {
    (void)step;
    (void)seconds;
  }
};

// Reports nothing; notices are dropped. For embedding and tests.
class SilentProgress final : public Progress {
 public:
  void begin(std::string_view, std::uint64_t) override {}
  void advance(std::uint64_t) override {}
  void end() override {}
  void notice(std::string_view) override {}
};

}  // namespace texmesh

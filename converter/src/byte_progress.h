// Progress through a text being parsed, reported once per MiB: often enough that a long parse shows
// progress and honours Ctrl-C (the report may throw Cancelled), rarely enough to cost nothing.
#pragma once

#include <cstddef>
#include <functional>

namespace texmesh {

using ByteProgressReport = std::function<void(std::size_t bytes_done)>;

class ByteProgress {
 public:
  explicit ByteProgress(const ByteProgressReport& report) : report_(report) {}
  void at(std::size_t bytes_done) {
    if (!report_ || bytes_done < next_) return;
    report_(bytes_done);
    next_ = bytes_done + kStep;
  }

 private:
  static constexpr std::size_t kStep = std::size_t{1} << 20;
  const ByteProgressReport& report_;
  std::size_t next_ = 0;
};

}  // namespace texmesh

// A small benchmark harness: candidates are timed interleaved (A B A B ...) in one process so machine
// noise hits both alike; each is also run once in a forked child to measure its own peak RSS.
#pragma once

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace texmesh::bench {

// A benchmark's main: an error (a missing file, a bad argument) is one line and exit code 1, not a
// terminate.
template <typename Run>
int guarded_main(const char* name, Run&& run) {
  try {
    return run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 1;
  }
}

struct Candidate {
  std::string name;
  std::function<void()> run;
};

struct Measurement {
  std::string name;
  double medianSeconds = 0;
  double minSeconds = 0;
  double peakRssMB = 0;  // peak resident set of a child process that ran the candidate once (0: not asked)
};

inline double resident_mb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
}

// Peak RSS of a forked child running `fn` once (includes the process's baseline, as users see it).
inline double child_peak_rss_mb(const std::function<void()>& fn) {
  int fds[2];
  if (pipe(fds) != 0) return -1;
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    fn();
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double mb = double(usage.ru_maxrss) / 1024.0;
    if (write(fds[1], &mb, sizeof mb) != sizeof mb) _exit(1);
    _exit(0);
  }
  close(fds[1]);
  double mb = -1;
  if (read(fds[0], &mb, sizeof mb) != sizeof mb) mb = -1;
  close(fds[0]);
  waitpid(pid, nullptr, 0);
  return mb;
}

inline std::vector<Measurement> measure(const std::vector<Candidate>& candidates, int repetitions, bool peak_rss = true) {
  std::vector<std::vector<double>> times(candidates.size());
  for (const auto& c : candidates) c.run();  // warm caches and page in the input once
  for (int r = 0; r < repetitions; ++r)
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      candidates[i].run();
      times[i].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  std::vector<Measurement> out;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    auto t = times[i];
    std::sort(t.begin(), t.end());
    out.push_back({candidates[i].name, t[t.size() / 2], t.front(), peak_rss ? child_peak_rss_mb(candidates[i].run) : 0.0});
  }
  return out;
}

}  // namespace texmesh::bench

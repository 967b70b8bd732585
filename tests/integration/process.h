// Runs a program the way a user would and captures what it prints and how it exits.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace texmesh::test {

struct RunResult {
  int exitCode = -1;     // -1 when killed by a signal
  int signal = 0;
  std::string out, err;  // stdout and stderr
};

class Process {
 public:
  explicit Process(const std::vector<std::string>& argv) {
    char out_t[] = "/tmp/texmesh-proc-out-XXXXXX", err_t[] = "/tmp/texmesh-proc-err-XXXXXX";
    const int out_fd = mkstemp(out_t), err_fd = mkstemp(err_t);
    out_path_ = out_t;
    err_path_ = err_t;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out_fd, 1);
      dup2(err_fd, 2);
      const int null_fd = open("/dev/null", O_RDONLY);
      dup2(null_fd, 0);
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
    close(out_fd);
    close(err_fd);
  }
  ~Process() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    std::filesystem::remove(out_path_);
    std::filesystem::remove(err_path_);
  }
  void signal(int sig) { kill(pid_, sig); }
  pid_t pid() const { return pid_; }
  RunResult wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    reaped_ = true;
    RunResult r;
    if (WIFEXITED(status)) r.exitCode = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    r.out = slurp(out_path_);
    r.err = slurp(err_path_);
    return r;
  }
  // The stderr printed so far (for waiting until a step has started).
  std::string err_so_far() const { return slurp(err_path_); }

 private:
  static std::string slurp(const std::string& p) {
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  pid_t pid_ = -1;
  bool reaped_ = false;
  std::string out_path_, err_path_;
};

inline RunResult run(const std::vector<std::string>& argv) { return Process(argv).wait(); }

}  // namespace texmesh::test

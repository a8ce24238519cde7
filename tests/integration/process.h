// Child processes for the tests: real binaries, real sockets, each started through
// common/process.h (SpawnLogged, SpawnWithOutput).
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "common/error.h"
#include "common/process.h"

namespace qs::testing {

// Starts argv[0] with argv, stdout and stderr appended to log_path. Returns the pid.
inline pid_t Spawn(const std::vector<std::string>& argv, const std::string& log_path) {
  return SpawnLogged(argv, log_path);
}

// Starts argv[0] with argv, its stdout to /dev/null and its stderr to err_path (truncated): what
// a program says on stderr alone. Returns the pid; IoError if it cannot be started.
inline pid_t SpawnStderrTo(const std::vector<std::string>& argv, const std::string& err_path) {
  const int out = open("/dev/null", O_WRONLY | O_CLOEXEC);
  const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  auto close_both = [&] {
    if (out >= 0) close(out);
    if (err >= 0) close(err);
  };
  if (out < 0 || err < 0) {
    close_both();
    throw IoError("cannot open /dev/null or " + err_path);
  }
  try {
    const pid_t pid = SpawnWithOutput(argv, out, err);
    close_both();
    return pid;
  } catch (...) {
    close_both();
    throw;
  }
}

// Runs a shell command, returns its exit status and stdout + stderr.
inline int Shell(const std::string& cmd, std::string* out) { return RunToCompletion({"/bin/sh", "-c", cmd}, out); }

// Waits up to timeout for pid to exit; returns its wait status, or -1 on timeout (still running).
inline int WaitExit(pid_t pid, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    if (std::chrono::steady_clock::now() >= deadline) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// SIGTERM, then SIGKILL if it has not exited after grace.
inline void Stop(pid_t pid, std::chrono::milliseconds grace = std::chrono::milliseconds(5000)) {
  kill(pid, SIGTERM);
  if (WaitExit(pid, grace) == -1) {
    kill(pid, SIGKILL);
    WaitExit(pid, std::chrono::milliseconds(5000));
  }
}

// SIGKILLs every process whose command line contains needle (cleanup after a failed test).
inline void KillMatching(const std::string& needle) {
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(entry.path() / "cmdline");
    std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (char& c : cmd) c = c == '\0' ? ' ' : c;
    if (cmd.find(needle) != std::string::npos && std::stol(name) != getpid()) kill(static_cast<pid_t>(std::stol(name)), SIGKILL);
  }
}

// Kills, when it goes out of scope, whatever a test started that is still running: a failed
// ASSERT must not leave learners and actors behind. For processes a test did not start itself
// (qs-train's children). Each needle must be unique to the test, e.g. its temporary folder or a
// run id that carries the test's pid: a shared one such as "--domain 42 " also matched another
// concurrent test's processes and killed them.
struct KillOnExit {
  std::vector<std::string> needles;
  ~KillOnExit() {
    for (const auto& n : needles) KillMatching(n);
  }
};

// SIGKILLs and reaps, when it goes out of scope, the children added to it that are still running.
// Cleanup by pid touches this test's own processes only: a command-line needle such as
// "--domain 42 " also matches another test's processes that happen to share the domain (pids
// modulo 200 give few domains), and killing those made concurrent tests fail. A child not yet
// reaped keeps its pid, so the pid cannot belong to anyone else.
struct KillChildrenOnExit {
  std::vector<pid_t> pids;
  pid_t Add(pid_t pid) {
    pids.push_back(pid);
    return pid;
  }
  ~KillChildrenOnExit() {
    for (pid_t p : pids) {
      int status = 0;
      if (waitpid(p, &status, WNOHANG) != 0) continue;  // exited (now reaped) or reaped before
      kill(p, SIGKILL);
      waitpid(p, &status, 0);
    }
  }
};

// A helper program whose stdout a test reads line by line while it runs (through a pipe; its
// stderr is the test's own). SIGKILLed and reaped if still running when the object goes away.
class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& argv) {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
    try {
      pid_ = SpawnWithOutput(argv, fds[1], -1);
    } catch (...) {
      close(fds[0]);
      close(fds[1]);
      throw;
    }
    close(fds[1]);
    out_fd_ = fds[0];
  }
  ~ChildProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_fd_ >= 0) close(out_fd_);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }

  // Reads stdout until a full line arrives (returned without '\n') or the timeout passes ("").
  std::string ReadLine(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      const size_t nl = buffer_.find('\n');
      if (nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return "";
      pollfd p{out_fd_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char chunk[4096];
      const ssize_t n = read(out_fd_, chunk, sizeof chunk);
      if (n <= 0) return "";  // closed: the child exited
      buffer_.append(chunk, static_cast<size_t>(n));
    }
  }

  // Exit status (WEXITSTATUS) or -1 if it did not exit within the timeout / died of a signal.
  int Wait(std::chrono::milliseconds timeout) {
    const int status = WaitExit(pid_, timeout);
    if (status == -1) return -1;
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  void Kill() {
    if (pid_ > 0) kill(pid_, SIGKILL);
  }

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string buffer_;
};

}  // namespace qs::testing

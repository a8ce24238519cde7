// Child processes for the integration tests: real binaries, real sockets.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "common/process.h"

namespace qs::testing {

// Starts argv[0] with argv, stdout and stderr appended to log_path. Returns the pid.
inline pid_t Spawn(const std::vector<std::string>& argv, const std::string& log_path) {
  return SpawnLogged(argv, log_path);
}

// Runs a shell command, returns its exit status and stdout + stderr.
inline int Shell(const std::string& cmd, std::string* out) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  out->clear();
  for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out->append(buf, n);
  const int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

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

}  // namespace qs::testing

// Helpers for the fault and hostile-input tests (faults_test.cpp, hostile_input_test.cpp): a tiny
// run, a DDS domain per test process, what /proc says about a child, and a listener that keeps
// the run's metrics and heartbeats the way any subscriber (qs-monitor) would.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/transport/participant.h"
#include "common/transport/reader.h"
#include "proto/metrics.pb.h"
#include "proto/status.pb.h"

namespace qs::testing {

// A domain of this test process: each integration suite has its offsets (0..49 between them:
// faults 20..29, security 40..49, ...), so concurrent test runs and suites never share one.
// At most 20 + 159 + 49 = 228, below transport.domain_id's limit of 230 (a pid % 180 spread let
// offset 40 reach 239 for some pids, and such a run refused its config).
// Children get it as "--domain=N" (process.h: cleanup is by pid, KillChildrenOnExit).
inline uint32_t DomainAt(uint32_t offset) { return 20 + static_cast<uint32_t>(getpid() % 160) + offset; }

// The smallest network and batch that train over DDS: 4 chunks of 16 steps (64 env steps) per
// update, with one env per actor.
inline std::string TinyRunConfig(const std::string& run, uint32_t domain, int64_t total_steps) {
  return "run_id: \"" + run + "\"\n"
         "scenario { preset: \"multi-room\" }\n"
         "env { max_steps: 20 }\n"
         "network { conv1_channels: 4 conv2_channels: 4 conv3_channels: 4 encoder_features: 16 "
         "action_features: 8 lstm_hidden: 16 head_hidden: 8 }\n"
         "ppo { n_envs: 2 n_steps: 32 seq_len: 16 minibatch_size: 32 total_steps: " + std::to_string(total_steps) + " }\n"
         "transport { domain_id: " + std::to_string(domain) + " heartbeat_period_s: 0.2 }\n";
}

inline std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// User + system CPU seconds of pid so far (/proc/<pid>/stat fields 14 and 15), all threads.
inline double CpuSeconds(pid_t pid) {
  const std::string stat = ReadText("/proc/" + std::to_string(pid) + "/stat");
  std::istringstream in(stat.substr(stat.rfind(')') + 2));  // after "pid (comm) "
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && in >> field; ++i) {
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// A "Vm..." line of /proc/<pid>/status in kB (VmRSS, VmHWM); -1 if absent.
inline int64_t StatusKb(pid_t pid, const std::string& key) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ":", 0) == 0) return std::stoll(line.substr(key.size() + 1));
  }
  return -1;
}

// "running", or how our child pid ended ("exit 1", "signal 9"); reaps it if it has.
inline std::string State(pid_t pid) {
  int status = 0;
  const pid_t r = waitpid(pid, &status, WNOHANG);
  if (r == 0) return "running";
  if (r != pid) return "gone";
  if (WIFSIGNALED(status)) return "signal " + std::to_string(WTERMSIG(status));
  return "exit " + std::to_string(WEXITSTATUS(status));
}
inline bool Running(pid_t pid) { return State(pid) == "running"; }

// Collects TrainingMetrics and actor heartbeats of one run on a thread of its own.
class RunListener {
 public:
  RunListener(Participant& participant, const std::string& run, const TransportConfig& tc)
      : metrics_(participant, kMetricsTopic, run, tc), status_(participant, kStatusTopic, run, tc),
        thread_([this] { Loop(); }) {}
  ~RunListener() {
    done_ = true;
    thread_.join();
  }

  std::vector<TrainingMetrics> metrics() {
    std::lock_guard lock(mu_);
    return seen_;
  }
  ActorStatus actor(uint32_t id) {
    std::lock_guard lock(mu_);
    return actors_[id];
  }
  // Polls pred (under the lock) every 20 ms until it holds or timeout passes.
  bool WaitFor(const std::function<bool(const std::vector<TrainingMetrics>&, const std::map<uint32_t, ActorStatus>&)>& pred,
               std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      {
        std::lock_guard lock(mu_);
        if (pred(seen_, actors_)) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  bool WaitForUpdate(uint64_t update, std::chrono::milliseconds timeout) {
    return WaitFor([&](const auto& m, const auto&) { return !m.empty() && m.back().update() >= update; }, timeout);
  }
  uint64_t last_update() {
    std::lock_guard lock(mu_);
    return seen_.empty() ? 0 : seen_.back().update();
  }

 private:
  void Loop() {
    std::vector<Received<TrainingMetrics>> m;
    std::vector<Received<Heartbeat>> h;
    while (!done_) {
      (void)metrics_.Take(&m, std::chrono::milliseconds(50));  // done_ is the loop's condition
      status_.TakeAvailable(&h, 256);
      std::lock_guard lock(mu_);
      for (auto& r : m) seen_.push_back(r.message);
      for (auto& r : h) {
        if (r.message.has_actor() && r.source == "actor-" + std::to_string(r.message.actor().actor_id()))
          actors_[r.message.actor().actor_id()] = r.message.actor();
      }
      m.clear();
      h.clear();
    }
  }

  Reader<TrainingMetrics> metrics_;
  Reader<Heartbeat> status_;
  std::mutex mu_;
  std::vector<TrainingMetrics> seen_;
  std::map<uint32_t, ActorStatus> actors_;
  std::atomic<bool> done_{false};
  std::thread thread_;  // last: started once everything it uses exists
};

}  // namespace qs::testing

#include "deploy/train/launcher.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>
#include <vector>

#include "common/config.h"
#include "common/error.h"
#include "common/process.h"
#include "common/transport/participant.h"
#include "common/transport/reader.h"
#include "common/transport/transport_config.h"
#include "proto/metrics.pb.h"

namespace qs {

using namespace std::chrono_literals;

int RunLauncher(const LaunchOptions& o) {
  RequireRange("--actors", o.actors, 1, 256);
  RequireRange("--envs", o.envs_per_actor, 1, 1024);
  RequireRange("--actor-nice", o.actor_nice, 0, 19);
  const std::string learner_bin = o.bin_dir + "/qs-learner", actor_bin = o.bin_dir + "/qs-actor";
  for (const auto& b : {learner_bin, actor_bin}) {
    if (access(b.c_str(), X_OK) != 0) throw IoError("cannot find " + b + " (build it: cmake --build --preset release)");
  }
  const RunConfig& cfg = o.config;
  ValidateRunId(cfg.run_id());
  const std::string run_dir = o.runs_dir + "/" + cfg.run_id();
  std::error_code ec;
  std::filesystem::create_directories(run_dir + "/logs", ec);
  if (ec) throw IoError("cannot create " + run_dir + "/logs: " + ec.message());
  const std::string config_path = run_dir + "/launch.pbtxt";
  {
    std::ofstream out(config_path);
    out << ToTextConfig(cfg);
    if (!out) throw IoError("cannot write " + config_path);
  }
  const std::string domain = std::to_string(cfg.transport().domain_id());

  // SIGINT/SIGTERM are blocked (qs-train's main installed SignalShutdown); poll them here.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);

  // The learner, the actors and qs-train share these cores. OpenMP threads that wait by spinning
  // (libgomp's default) burn the CPU the other processes need; waiting threads sleep instead.
  // libgomp reads this when a process starts, so it is set for the children here.
  setenv("OMP_WAIT_POLICY", "PASSIVE", /*overwrite=*/0);
  const pid_t learner = SpawnLogged({learner_bin, "--config", config_path, "--runs-dir", o.runs_dir, "--checkpoint-every",
                               std::to_string(o.checkpoint_every)},
                              run_dir + "/logs/learner.log");
  std::map<int, pid_t> actors;  // actor id -> pid
  auto start_actor = [&](int id) {
    actors[id] = SpawnLogged({actor_bin, "--run", cfg.run_id(), "--actor-id", std::to_string(id), "--envs",
                        std::to_string(o.envs_per_actor), "--domain", domain, "--profile", cfg.transport().profile(),
                        "--nice", std::to_string(o.actor_nice)},
                       run_dir + "/logs/actor-" + std::to_string(id) + ".log");
  };
  for (int id = 0; id < o.actors; ++id) start_actor(id);
  std::fprintf(stderr, "qs-train: run '%s': learner (pid %d) and %d actors x %d envs; logs in %s/logs\n",
               cfg.run_id().c_str(), learner, o.actors, o.envs_per_actor, run_dir.c_str());

  Participant participant(cfg.transport(), "qs-train");
  Reader<TrainingMetrics> metrics(participant, kMetricsTopic, cfg.run_id(), cfg.transport());
  std::vector<Received<TrainingMetrics>> got;
  const bool tty = isatty(STDERR_FILENO);
  int restarts = 0, learner_status = -1;
  bool stopping = false;
  const auto t0 = std::chrono::steady_clock::now();
  while (true) {
    // Ctrl-C / SIGTERM: the learner first (it saves its weights), the actors after it exits.
    timespec zero{0, 0};
    if (!stopping && sigtimedwait(&stop_signals, nullptr, &zero) > 0) {
      std::fprintf(stderr, "\nqs-train: stopping: the learner saves its weights first\n");
      kill(learner, SIGTERM);
      stopping = true;
    }
    int status = 0;
    if (waitpid(learner, &status, WNOHANG) == learner) {
      learner_status = status;
      break;
    }
    for (auto& [id, pid] : actors) {
      if (waitpid(pid, &status, WNOHANG) != pid) continue;
      if (stopping || restarts >= o.max_restarts) continue;
      ++restarts;
      std::fprintf(stderr, "\nqs-train: actor %d (pid %d) died (%s %d); restarting (%d/%d)\n", id, pid,
                   WIFSIGNALED(status) ? "signal" : "exit", WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status),
                   restarts, o.max_restarts);
      start_actor(id);
    }
    got.clear();
    metrics.Take(&got, 200ms);
    for (const auto& r : got) {
      const TrainingMetrics& m = r.message;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = m.env_steps() / std::max(1e-9, wall);
      const double eta = rate > 0 ? (cfg.ppo().total_steps() - m.env_steps()) / rate : 0;
      std::fprintf(stderr, "%supdate %lu  env steps %ld/%ld  %.0f steps/s  return %.2f  success %.2f  H_mu %.3f  actors %u  ETA %.0f s%s",
                   tty ? "\r" : "", static_cast<unsigned long>(m.update()), static_cast<long>(m.env_steps()),
                   static_cast<long>(cfg.ppo().total_steps()), rate, m.episodes().mean_return(), m.episodes().success_rate(),
                   m.episodes().mean_final_entropy(), m.actors_alive(), eta, tty ? "   " : "\n");
    }
  }
  for (auto& [id, pid] : actors) kill(pid, SIGTERM);
  for (auto& [id, pid] : actors) {
    int status = 0;
    for (int i = 0; i < 100 && waitpid(pid, &status, WNOHANG) == 0; ++i) std::this_thread::sleep_for(50ms);
    if (waitpid(pid, &status, WNOHANG) == 0) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
    }
  }
  const int code = WIFEXITED(learner_status) ? WEXITSTATUS(learner_status) : 128 + WTERMSIG(learner_status);
  std::fprintf(stderr, "\nqs-train: learner exited with %d; weights in %s/checkpoints/weights.pb, metrics in %s/metrics.jsonl\n",
               code, run_dir.c_str(), run_dir.c_str());
  return code;
}

}  // namespace qs

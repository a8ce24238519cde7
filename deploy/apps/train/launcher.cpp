#include "deploy/apps/train/launcher.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/config/text_config.h"
#include "common/error.h"
#include "common/process.h"
#include "common/transport/participant.h"
#include "common/transport/reader.h"
#include "common/transport/transport_config.h"
#include "learner/checkpoint_store.h"
#include "learner/service/run_folder.h"
#include "proto/metrics.pb.h"

namespace qs {

using namespace std::chrono_literals;

namespace {

// The child processes of one launch and how they are started, restarted and stopped.
class Children {
 public:
  Children(const LaunchOptions& o, std::string run_dir) : o_(o), run_dir_(std::move(run_dir)) {}

  void StartLearner(const std::string& config_path) {
    std::vector<std::string> argv = {o_.bin_dir + "/qs-learner", "--config", config_path, "--runs-dir", o_.runs_dir,
                                     "--checkpoint-every", std::to_string(o_.checkpoint_every),
                                     "--keep-checkpoints", std::to_string(o_.keep_checkpoints)};
    if (o_.resume) argv.push_back("--resume");
    if (!o_.warm_start.empty()) argv.insert(argv.end(), {"--warm-start", o_.warm_start});
    if (!o_.keystore.empty()) argv.insert(argv.end(), {"--keystore", o_.keystore, "--identity", "learner"});
    learner_ = SpawnLogged(argv, run_dir_ + "/logs/learner.log");
  }
  void StartActor(int id) {
    const TransportConfig& tc = o_.config.transport();
    std::vector<std::string> argv = {o_.bin_dir + "/qs-actor", "--run", o_.config.run_id(), "--actor-id", std::to_string(id),
                                     "--envs", std::to_string(o_.envs_per_actor), "--domain", std::to_string(tc.domain_id()),
                                     "--profile", tc.profile(), "--nice", std::to_string(o_.actor_nice)};
    if (!o_.keystore.empty()) argv.insert(argv.end(), {"--keystore", o_.keystore, "--identity", "actor-" + std::to_string(id)});
    actors_[id] = SpawnLogged(argv, run_dir_ + "/logs/actor-" + std::to_string(id) + ".log");
  }
  pid_t learner() const { return learner_; }

  // The learner's wait status once it has exited.
  std::optional<int> LearnerExited() {
    int status = 0;
    if (waitpid(learner_, &status, WNOHANG) == learner_) return status;
    return std::nullopt;
  }

  // Restarts every actor that died, up to max_restarts in all; none while stopping.
  void RestartDeadActors(bool stopping) {
    for (auto& [id, pid] : actors_) {
      int status = 0;
      if (waitpid(pid, &status, WNOHANG) != pid) continue;
      if (stopping || restarts_ >= o_.max_restarts) continue;
      ++restarts_;
      std::fprintf(stderr, "\nqs-train: actor %d (pid %d) died (%s %d); restarting (%d/%d)\n", id, pid,
                   WIFSIGNALED(status) ? "signal" : "exit", WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status),
                   restarts_, o_.max_restarts);
      StartActor(id);
    }
  }

  // SIGTERM to every actor, SIGKILL to those still there after 5 s.
  void StopActors() {
    for (auto& [id, pid] : actors_) kill(pid, SIGTERM);
    for (auto& [id, pid] : actors_) {
      int status = 0;
      for (int i = 0; i < 100 && waitpid(pid, &status, WNOHANG) == 0; ++i) std::this_thread::sleep_for(50ms);
      if (waitpid(pid, &status, WNOHANG) == 0) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
      }
    }
  }

 private:
  const LaunchOptions& o_;
  std::string run_dir_;
  pid_t learner_ = -1;
  std::map<int, pid_t> actors_;  // actor id -> pid
  int restarts_ = 0;
};

// Env steps per second of this launch only (a resumed or warm-started run starts at
// steps_at_start), so that the rate and ETA stay true.
double LaunchRate(const TrainingMetrics& m, int64_t steps_at_start, double wall_s) {
  return (m.env_steps() - std::max<int64_t>(0, steps_at_start)) / std::max(1e-9, wall_s);
}

// The one live progress line of a metrics message.
void PrintProgress(const TrainingMetrics& m, int64_t total_steps, int64_t steps_at_start, double wall_s, bool tty) {
  const double rate = LaunchRate(m, steps_at_start, wall_s);
  const double eta = rate > 0 ? (total_steps - m.env_steps()) / rate : 0;
  std::fprintf(stderr, "%supdate %lu  env steps %ld/%ld  %.0f steps/s  return %.2f  success %.2f  H_mu %.3f  actors %u  ETA %.0f s%s",
               tty ? "\r" : "", static_cast<unsigned long>(m.update()), static_cast<long>(m.env_steps()),
               static_cast<long>(total_steps), rate, m.episodes().mean_return(), m.episodes().success_rate(),
               m.episodes().mean_final_entropy(), m.actors_alive(), eta, tty ? "   " : "\n");
}

// What the user got and where, once the learner has exited: the last window's metrics, the run
// folder, and the commands that come next (TensorBoard, a 200-episode evaluation in the headline
// mode, sampled; docs/evaluation.md, and how to continue the run).
void PrintSummary(const RunConfig& cfg, const std::string& run_dir, const std::string& bin_dir_abs, int code,
                  double wall_s, const std::optional<TrainingMetrics>& last, double last_wall_s, int64_t steps_at_start,
                  const std::optional<ValidationResult>& best) {
  const RunFolder folder{run_dir};
  const std::string bin_dir = std::filesystem::proximate(bin_dir_abs).string();  // build/release/bin from the repo
  std::fprintf(stderr, "\nqs-train: run '%s' %s after %.0f s (learner exit code %d)\n", cfg.run_id().c_str(),
               code == 0 ? "finished" : "stopped", wall_s, code);
  if (last) {
    const double rate = LaunchRate(*last, steps_at_start, last_wall_s);  // what the progress line showed last
    std::fprintf(stderr, "  last window  update %lu, %ld env steps, %.0f env steps/s: success %.2f, H_mu %.3f, return %.2f\n",
                 static_cast<unsigned long>(last->update()), static_cast<long>(last->env_steps()), rate,
                 last->episodes().success_rate(), last->episodes().mean_final_entropy(), last->episodes().mean_return());
  } else {
    std::fprintf(stderr, "  last window  no update finished in this launch\n");
  }
  std::fprintf(stderr, "  run folder   %s (metrics.jsonl, tb/, checkpoints/, logs/)\n", run_dir.c_str());
  std::fprintf(stderr, "  policy       %s\n", folder.weights().c_str());
  if (best)
    std::fprintf(stderr, "  best         %s (v%lu, %ld env steps: validation success %.2f / %.2f, %s)\n",
                 folder.best().c_str(), static_cast<unsigned long>(best->policy_version()),
                 static_cast<long>(best->env_steps()), best->success_256(), best->success_512(), best->mode().c_str());
  std::fprintf(stderr, "  TensorBoard  tensorboard --logdir %s\n", folder.tensorboard().c_str());
  std::fprintf(stderr, "  evaluate     %s/qs-eval --policy %s --config %s --episodes 200\n", bin_dir.c_str(),
               folder.weights().c_str(), folder.config().c_str());
  std::fprintf(stderr, "  continue     %s/qs-train --run %s --resume --env-steps N\n", bin_dir.c_str(), cfg.run_id().c_str());
}

// Creates <run_dir>/logs and writes the config the learner reads to <run_dir>/launch.pbtxt.
std::string WriteLaunchConfig(const RunConfig& cfg, const std::string& run_dir) {
  std::error_code ec;
  std::filesystem::create_directories(run_dir + "/logs", ec);
  if (ec) throw IoError("cannot create " + run_dir + "/logs: " + ec.message());
  const std::string path = run_dir + "/launch.pbtxt";
  std::ofstream out(path);
  out << ToTextConfig(cfg);
  if (!out) throw IoError("cannot write " + path);
  return path;
}

bool HasCheckpoints(const std::string& run_dir) {
  const std::string dir = RunFolder{run_dir}.checkpoints();
  std::error_code ec;
  return std::filesystem::is_directory(dir, ec) && !CheckpointStore(dir, 1).List().empty();
}

}  // namespace

std::string FreshRunId(const std::string& runs_dir, const std::string& run_id) {
  if (!HasCheckpoints(runs_dir + "/" + run_id)) return run_id;
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &local);
  const std::string base = run_id + "-" + stamp;
  std::string id = base;
  std::error_code ec;
  for (int n = 2; std::filesystem::exists(runs_dir + "/" + id, ec); ++n) id = base + "-" + std::to_string(n);
  return id;
}

void MakeRunKeystore(const std::string& bin_dir, const std::string& dir, const std::string& run_id, int actors,
                     const std::string& log_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // A keystore copied from elsewhere (qs-keys export) has no CA keys: use its identities as they are.
  if (fs::exists(dir, ec) && !fs::exists(fs::path(dir) / "private" / "identity_ca.key", ec)) return;
  const std::string tool = bin_dir + "/qs-keys";
  if (access(tool.c_str(), X_OK) != 0) throw IoError("cannot find " + tool + " (the build copies it there)");
  fs::create_directories(fs::path(log_path).parent_path(), ec);
  const pid_t pid = SpawnLogged({tool, "run", dir, "--actors", std::to_string(actors), "--run", run_id}, log_path);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string last;  // qs-keys's own one-line error
    std::ifstream in(log_path);
    for (std::string line; std::getline(in, line);) {
      if (!line.empty()) last = line;
    }
    throw ConfigError(dir + ": qs-keys could not make the run's keystore: " + last);
  }
}

int RunLauncher(const LaunchOptions& o) {
  RequireRange("--actors", o.actors, 1, 256);
  RequireRange("--envs", o.envs_per_actor, 1, 1024);
  RequireRange("--nice", o.actor_nice, 0, 19);
  for (const char* b : {"/qs-learner", "/qs-actor"}) {
    if (access((o.bin_dir + b).c_str(), X_OK) != 0) {
      throw IoError("cannot find " + o.bin_dir + b + " (build it: cmake --build --preset release)");
    }
  }
  const RunConfig& cfg = o.config;
  ValidateRunId(cfg.run_id());
  // Before any child starts: an identity that does not check out stops the launch in one line.
  const SecurityConfig security{o.keystore, o.keystore.empty() ? "" : "monitor"};
  if (security.enabled()) {
    CheckKeystore(security);
    CheckKeystore({o.keystore, "learner"});
    for (int id = 0; id < o.actors; ++id) CheckKeystore({o.keystore, "actor-" + std::to_string(id)});
  }
  const std::string run_dir = o.runs_dir + "/" + cfg.run_id();
  const std::string config_path = WriteLaunchConfig(cfg, run_dir);

  // SIGINT/SIGTERM are blocked (qs-train's main installed SignalShutdown); poll them here.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);

  // The learner, the actors and qs-train share these cores. OpenMP threads that wait by spinning
  // (libgomp's default) burn the CPU the other processes need; waiting threads sleep instead.
  // libgomp reads this when a process starts, so it is set for the children here.
  setenv("OMP_WAIT_POLICY", "PASSIVE", /*overwrite=*/0);
  Children children(o, run_dir);
  children.StartLearner(config_path);
  for (int id = 0; id < o.actors; ++id) children.StartActor(id);
  std::fprintf(stderr, "qs-train: run '%s': learner (pid %d) and %d actors x %d envs; logs in %s/logs\n",
               cfg.run_id().c_str(), children.learner(), o.actors, o.envs_per_actor, run_dir.c_str());

  Validator validator(o.validation, cfg, run_dir);
  Participant participant(cfg.transport(), "qs-train", security);
  Reader<TrainingMetrics> metrics(participant, kMetricsTopic, cfg.run_id(), cfg.transport());
  std::vector<Received<TrainingMetrics>> got;
  const bool tty = isatty(STDERR_FILENO);
  bool stopping = false;
  std::optional<int> learner_status;
  const int64_t batch_steps = int64_t{cfg.ppo().n_envs()} * cfg.ppo().n_steps();
  int64_t steps_at_start = -1;  // env steps of the run when this launch began, from the first metrics
  std::optional<TrainingMetrics> last;  // the newest update's metrics, for the summary
  double last_wall = 0;                 // and when it arrived (s since the launch)
  const auto t0 = std::chrono::steady_clock::now();
  while (!(learner_status = children.LearnerExited())) {
    // Ctrl-C / SIGTERM: the learner first (it saves its weights), the actors after it exits.
    timespec zero{0, 0};
    if (!stopping && sigtimedwait(&stop_signals, nullptr, &zero) > 0) {
      std::fprintf(stderr, "\nqs-train: stopping: the learner saves its weights first\n");
      kill(children.learner(), SIGTERM);
      stopping = true;
    }
    children.RestartDeadActors(stopping);
    got.clear();
    (void)metrics.Take(&got, 200ms);  // at most 200 ms; the loop's conditions are the learner and the signals
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& r : got) {
      // The first update's batch was collected in this launch: the run stood one batch earlier.
      if (steps_at_start < 0) steps_at_start = std::max<int64_t>(0, r.message.env_steps() - batch_steps);
      PrintProgress(r.message, cfg.ppo().total_steps(), steps_at_start, wall, tty);
      last = r.message;
      last_wall = wall;
      validator.OnUpdate(r.message);
    }
    validator.Poll();
  }
  children.StopActors();
  const int status = *learner_status;
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  // A finished run's last evaluations are waited for (the cores are free now); a stopped one's
  // evaluation is abandoned with it.
  if (code == 0 && !stopping) validator.Finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  PrintSummary(cfg, run_dir, o.bin_dir, code, wall, last, last_wall, steps_at_start, validator.best());
  return code;
}

}  // namespace qs

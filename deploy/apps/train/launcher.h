// The local launcher behind qs-train: one qs-learner and N qs-actor child processes on loopback
// DDS, supervised.
//
//   * starts the learner with the run's config (written to <run_dir>/launch.pbtxt) and N actors
//     with distinct actor ids, all on the run's domain with the shipped "local" profile;
//   * restarts an actor that dies (kill -9 included), with the same actor id, at most
//     max_restarts times in total;
//   * on SIGINT/SIGTERM sends SIGTERM to the learner (which saves its weights and exits) and
//     then to the actors;
//   * shows one live progress line from the run's TrainingMetrics (env steps, steps/s, updates,
//     return, success rate, ETA), subscribing like any other DDS reader;
//   * stops when the learner exits (at the step budget) and returns its exit code;
//   * with validation.every, evaluates every that many updates' checkpoint on the validation
//     worlds at low priority and keeps the best policy in <run_dir>/best/ (validator.h);
//   * with resume, starts the learner with --resume: the run goes on from its newest checkpoint
//     (same version counter, schedule and RNG) towards the same ppo.total_steps.
//   * with a keystore, starts every child with --keystore and its own identity (learner,
//     actor-<id>) and subscribes as the identity monitor itself: nothing of the run is then
//     readable or writable by a process without one of the keystore's identities;
//   * runs the actors at niceness actor_nice (10): the learner's update is the larger share of
//     the work and waits for its slowest OpenMP thread, so on shared cores it comes first and
//     the actors fill the gaps (2 actors on 2 cores: ~340 -> ~390 env steps/s, docs/benchmarks.md).
// Children's output goes to <run_dir>/logs/{learner,actor-N}.log.
#pragma once

#include <string>

#include "deploy/apps/train/validator.h"
#include "proto/config.pb.h"

namespace qs {

struct LaunchOptions {
  RunConfig config;            // run_id, budget (ppo.total_steps), transport, everything else
  std::string runs_dir = "runs";
  std::string bin_dir;         // where qs-learner and qs-actor are
  int actors = 1;
  int envs_per_actor = 4;
  int checkpoint_every = 10;
  int keep_checkpoints = 5;    // the newest kept (qs-learner --keep-checkpoints)
  ValidationOptions validation;  // --eval-every: evaluations on the validation worlds (validator.h)
  int max_restarts = 20;
  int actor_nice = 10;         // 0..19
  bool resume = false;         // the learner continues the run from its newest checkpoint
  std::string warm_start;      // or starts it from a model folder (qs-learner --warm-start)
  // DDS Security: a keystore with the identities learner, actor-<id> for every actor and
  // monitor (this supervisor's); "" = unsecured. qs-train --secure makes it (MakeRunKeystore).
  std::string keystore;
};

// qs-train --secure: creates (or completes) the keystore dir for a run of `actors` actors with
// bin_dir's qs-keys (`qs-keys run`, its output appended to log_path), unless dir exists without
// its CA keys (a copied keystore: used as it is). RunLauncher checks every identity it needs.
// ConfigError with qs-keys's error otherwise.
void MakeRunKeystore(const std::string& bin_dir, const std::string& dir, const std::string& run_id, int actors,
                     const std::string& log_path);

// run_id itself while <runs_dir>/<run_id> holds no checkpoint; otherwise
// "<run_id>-YYYYmmdd-HHMMSS" (local time), with "-2", "-3", ... appended while that is taken too.
std::string FreshRunId(const std::string& runs_dir, const std::string& run_id);

// Returns the learner's exit code (0 on a completed budget). ConfigError / IoError for bad input.
int RunLauncher(const LaunchOptions& options);

}  // namespace qs

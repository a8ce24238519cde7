// In-process training: K envs (BatchedEnv) + PolicyNet + PpoUpdater in one process, no
// transport. The distributed learner reuses the same PpoUpdater step; the actor service reuses
// the collector's way of acting.
//
// Every update writes the learner's TrainingMetrics (the same JSON line format, metrics_log.h)
// to <run_dir>/metrics.jsonl and TensorBoard scalars to <run_dir>/tb/, without what only a
// distributed run has (policy lag, dropped chunks, actors alive), and saves the weights to
// <run_dir>/checkpoints/weights.pb (atomically) every checkpoint_every updates and at the end.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "proto/config.pb.h"

namespace qs {

struct TrainerOptions {
  RunConfig config;
  std::string run_dir;
  int threads = 2;             // env-stepping threads in total (the caller included)
  int checkpoint_every = 10;   // updates
};

struct TrainerProgress {
  int64_t update = 0, env_steps = 0, total_steps = 0;
  double steps_per_s = 0, mean_return = 0, success_rate = 0, final_entropy = 1;
  int episodes = 0;
};

// Runs until config.ppo.total_steps env steps. ConfigError for a bad config, IoError if the run
// folder cannot be written. progress is called after every update (may be empty).
void RunInProcessTraining(const TrainerOptions& options, const std::function<void(const TrainerProgress&)>& progress);

}  // namespace qs

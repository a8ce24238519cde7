// A learner run's checkpointing: resume or refuse at the start, then a checkpoint and the bare
// weights at each save. Both files are written to a temporary name and renamed (checkpoint_store.h,
// common/nn/weights_io.h), so a crash at any moment leaves the previous ones intact.
#pragma once

#include <cstdint>
#include <string>

#include "common/config/config_fwd.h"
#include "learner/checkpoint_store.h"
#include "learner/ppo/ppo_updater.h"
#include "learner/service/run_folder.h"

namespace qs {

class RunCheckpoints {
 public:
  // Keeps the newest `keep` checkpoints in folder.checkpoints().
  RunCheckpoints(const RunFolder& folder, int keep);

  // With resume: restores the newest valid checkpoint into *updater (weights, Adam moments,
  // version, env steps, schedule, RNG) and returns its update count; damaged checkpoints are
  // skipped with a warning; IoError if none is usable. Without resume: 0, or ConfigError naming
  // the run if its folder already holds checkpoints, so that nothing is overwritten.
  int64_t Begin(bool resume, const std::string& run_id, PpoUpdater* updater);

  // A warm start from a shipped model folder (models/NAME: weights.pb and metrics.jsonl), for a
  // run whose own folder is gone (a fresh machine with only the repository): the weights, their
  // policy version, and the env steps and update count of metrics.jsonl's last line, so that the
  // learning-rate schedule and the budget go on where they were, and with ppo.normalize_reward
  // the return statistics of that line (a line without them, written before they were logged,
  // starts them afresh, with a warning). The Adam moments and the shuffling stream start afresh
  // (their cost is measured in docs/results.md). Returns the
  // update count. IoError naming the file if one is missing or unreadable; LayoutError if the
  // weights do not fit the network.
  static int64_t WarmStart(const std::string& model_dir, PpoUpdater* updater);

  // A checkpoint of the updater after `update` updates, then the bare weights (weights.pb).
  void Save(const PpoUpdater& updater, const RunConfig& cfg, int64_t update);

  const std::string& dir() const { return store_.dir(); }

 private:
  CheckpointStore store_;
  std::string weights_path_;
};

}  // namespace qs

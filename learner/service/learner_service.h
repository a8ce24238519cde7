// The learner service (qs-learner): owns a run, trains on the chunks actors stream, broadcasts
// weights.
//
//   1. publishes the RunConfig on qs/run and the initial PolicyWeights (version 0) on
//      qs/weights (both transient-local, keep-last 1: a late actor gets the latest at once);
//   2. takes RolloutChunks from qs/rollout, checks each (CheckChunk: run, shapes, finite, ranges)
//      and drops chunks whose policy_version is more than transport.max_policy_lag behind,
//      counting every drop by reason; accepted chunks fill the rows of a batch of
//      ppo.n_envs * ppo.n_steps / ppo.seq_len chunks (16 x 512 steps by default);
//   3. for each full batch runs PpoUpdater::Update, publishes the new weights, TrainingMetrics on
//      qs/metrics, appends them to <run_dir>/metrics.jsonl and as TensorBoard scalars to
//      <run_dir>/tb/, and every checkpoint_every updates saves a checkpoint (weights, Adam
//      state, counters, RNG, RunConfig; atomic, the last keep_checkpoints kept) to
//      <run_dir>/checkpoints/ plus the bare weights to checkpoints/weights.pb (what qs-eval reads);
//   4. publishes a LearnerStatus heartbeat every transport.heartbeat_period_s and counts
//      actors alive from theirs;
//   5. records every accepted chunk (at the moment it enters the batch) and every episode
//      summary to <run_dir>/rollouts/ (RolloutStore, learner/replay/rollout_store.h) unless
//      storage.record_rollouts is off; a failed write (disk full, unwritable folder) stops the
//      recording, not the training, and is reported in TrainingMetrics.recording.
// With from_replay the chunks come from `qs-replay publish`: the lag filter is off (stored chunks
// carry the versions of the run that made them), every other check stays, and nothing is
// recorded (the chunks are stored already, in the run they came from).
// While no chunks arrive it waits on a DDS waitset (no spinning). Run() returns after
// ppo.total_steps env steps, or when shutdown is requested (SIGINT/SIGTERM in qs-learner),
// after saving a checkpoint. With resume, it first restores the newest valid checkpoint of the
// run (same version counter, schedule and RNG: actors keep going); without it, a run folder that
// already holds checkpoints is refused (ConfigError) so nothing is overwritten.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "common/transport/participant.h"
#include "proto/config.pb.h"

namespace qs {

struct LearnerOptions {
  RunConfig config;
  std::string run_dir;
  int checkpoint_every = 10;  // updates
  int keep_checkpoints = 5;
  bool resume = false;
  std::string warm_start;  // a model folder to start from (RunCheckpoints::WarmStart), or empty
  bool from_replay = false;
};

class LearnerService {
 public:
  // ConfigError for a bad config; IoError if the run folder cannot be written.
  LearnerService(const LearnerOptions& options, Participant* participant);
  ~LearnerService();
  // Returns the number of updates done, once everything is saved. The DDS endpoints live until
  // the service is destroyed, so that the caller can bound their teardown first (qs-learner arms
  // ExitAfter, then destroys the service); the service itself never ends the process.
  int64_t Run();

 private:
  struct Loop;
  LearnerOptions opt_;
  Participant* participant_;
  std::unique_ptr<Loop> loop_;  // what Run() built
};

}  // namespace qs

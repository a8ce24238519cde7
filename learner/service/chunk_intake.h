// The learner's chunk intake: every RolloutChunk from qs/rollout is checked (CheckChunk: run,
// shapes, finite floats, ranges), gaps in an env's chunk indices are counted as lost, chunks more
// than max_policy_lag versions behind the learner (or from its future) are dropped as stale, and
// accepted chunks fill the rows of one update's batch. Every refusal is counted by reason, in the
// DroppedChunks of TrainingMetrics (all but `unparsable`, which the transport reader counts).
//
// With lag_filter off (a learner fed by `qs-replay publish`) stored chunks carry the versions of
// the run that made them, so only the lag check is skipped. Not thread-safe: the learner's loop
// owns it.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>

#include "common/rollout/rollout_batch.h"
#include "common/rollout/rollout_chunk.h"
#include "proto/metrics.pb.h"
#include "proto/rollout.pb.h"

namespace qs {

class ChunkIntake {
 public:
  // rows chunks of shape.steps steps make one batch.
  ChunkIntake(const ChunkShape& shape, int64_t rows, int max_policy_lag, bool lag_filter);

  // Checks chunk against the shape and the learner's current policy version; if it is accepted,
  // copies it into the next row of the batch and returns true. source names the sender in logs.
  bool Offer(const RolloutChunk& chunk, uint64_t learner_version, const std::string& source);

  int64_t rows() const { return rows_; }
  int64_t filled() const { return filled_; }
  int64_t needed() const { return rows_ - filled_; }
  bool full() const { return filled_ == rows_; }
  const RolloutBatch& batch() const { return batch_; }

  // Counts since construction (unparsable stays 0: the reader counts those).
  const DroppedChunks& dropped() const { return dropped_; }
  // Policy lag of the chunks in the current batch (0 when it is empty).
  float mean_lag() const { return filled_ ? static_cast<float>(lag_sum_ / filled_) : 0.0f; }
  uint32_t max_lag() const { return lag_max_; }
  // Whose chunks filled the batch, at which versions: "actor 0: 3 chunks v4..v5; actor 1: ...".
  std::string DescribeSources() const;

  // Empties the batch (after an update); the counters and chunk indices carry on.
  void StartNextBatch();

 private:
  // Counts a refusal under its reason and logs it; false for kNone.
  bool Refuse(ChunkProblem problem, const std::string& source);

  struct ActorChunks {
    uint64_t chunks = 0, min_version = UINT64_MAX, max_version = 0;
  };
  ChunkShape shape_;
  int64_t rows_;
  int max_policy_lag_;
  bool lag_filter_;
  RolloutBatch batch_;
  int64_t filled_ = 0;
  double lag_sum_ = 0;
  uint32_t lag_max_ = 0;
  DroppedChunks dropped_;
  std::map<std::pair<uint32_t, uint32_t>, uint64_t> next_chunk_;  // (actor, env) -> expected index
  std::map<uint32_t, ActorChunks> sources_;                      // of the current batch
  std::string detail_;
};

}  // namespace qs

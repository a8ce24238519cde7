// Reward normalisation (ppo.normalize_reward): rewards are divided by a running standard deviation
// of the discounted return before GAE, so that the value targets are of order 1 whatever the
// scenario's reward scale (multi-room returns are ~80: unscaled, the value loss dominates the
// gradient the encoders share with the actor, and the global-norm clip).
//
// Stable-Baselines3's VecNormalize(norm_reward=True) and CleanRL's NormalizeReward keep, per env,
// the discounted sum of past rewards R_t = gamma R_{t-1} + r_t and divide by sqrt(Var[R] + eps),
// Var over every R seen. A learner batch cannot carry R: its rows are filled by chunks in arrival
// order, not by the same env from one batch to the next. What is measured here instead is each
// step's discounted return to go, G_t = r_t + gamma G_{t+1}, cut at a termination, bootstrapped
// from the behaviour value at a truncation and after the batch's last step. That is the raw-unit
// counterpart of the value target itself, the quantity the normalisation is there to scale.
// The behaviour values are in scaled units (the critic learns scaled returns), so they are
// divided by the scale in use to bootstrap in raw units.
//
// Statistics merge batch by batch (Chan et al.'s parallel variance), population variance as SB3's
// RunningMeanStd. Not thread-safe; saved in checkpoints and in every metrics line (proto/return_stats.proto).
#pragma once

#include <string>

#include "common/rollout/rollout_batch.h"
#include "proto/return_stats.pb.h"

namespace qs {

class ReturnScale {
 public:
  // Adds the discounted return of every step of batch (a well-formed one) to the statistics.
  void Observe(const RolloutBatch& batch, double gamma);

  // What rewards are multiplied by: 1 / sqrt(Var[G] + 1e-8); 1 before any observation.
  float scale() const;

  double count() const { return count_; }
  double mean() const { return mean_; }
  double variance() const { return count_ > 0 ? m2_ / count_ : 0.0; }

  ReturnStats ToProto() const;
  // stats must be usable (Problem(stats) empty: a checkpoint's and a warm start's are checked).
  void FromProto(const ReturnStats& stats);
  // What makes stats unusable ("return_stats not finite", "return_stats count or m2 below 0"),
  // or empty.
  static std::string Problem(const ReturnStats& stats);

 private:
  double count_ = 0, mean_ = 0, m2_ = 0;
};

}  // namespace qs

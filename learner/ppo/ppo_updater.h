// One recurrent-PPO update of a PolicyNet from a RolloutBatch: the learner's step, reused by the
// in-process trainer and by qs-learner.
//
//   Update(batch):  check the batch; with ppo.normalize_reward, add its returns to the running
//   statistics and scale its rewards; GAE; for n_epochs: shuffle the sequences, and for every
//   minibatch: gather -> Evaluate -> PPO loss -> Backward -> global-norm clip -> Adam.
//
// The learning rate comes from the schedule at the env-step count when the update starts; every
// update, applied or skipped, then adds the batch's samples to env_steps(). A non-finite value
// anywhere (in the batch, a loss, the gradient norm or the new parameters) abandons the update:
// parameters and Adam state are restored to what they were before it, version() does not move,
// and the stats say skipped with the reason. Not thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/nn/policy_net.h"
#include "common/random.h"
#include "learner/optim/adam.h"
#include "learner/optim/schedule.h"
#include "learner/ppo/minibatch.h"
#include "learner/ppo/ppo_loss.h"
#include "learner/ppo/return_scale.h"
#include "common/rollout/rollout_batch.h"
#include "proto/ppo_config.pb.h"

namespace qs {

struct UpdateStats {
  bool skipped = false;
  std::string skip_reason;  // empty unless skipped
  // Means over the update's minibatches (those run before a skip, if any).
  double loss = 0, policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
  double grad_norm = 0;           // before clipping
  double explained_variance = 0;  // of the behaviour values for the GAE returns, over the batch
  double learning_rate = 0;
  double reward_scale = 1;        // what the rewards were multiplied by (ppo.normalize_reward)
  std::optional<ReturnStats> return_stats;  // with ppo.normalize_reward: the statistics after the update (skipped or not)
  int64_t minibatches = 0;
  int64_t samples = 0;            // samples trained on: epochs x batch
  double seconds = 0;             // wall time of the update
  double samples_per_s = 0;       // samples / seconds: forward + backward + Adam throughput
  uint64_t version = 0;           // policy version after the update
  int64_t env_steps = 0;          // env steps consumed so far, this batch included
};

class PpoUpdater {
 public:
  // cfg is validated (ConfigError). net must outlive the updater and have state_size() matching
  // the batches it is given.
  PpoUpdater(const PpoConfig& cfg, nn::PolicyNet* net);

  UpdateStats Update(const RolloutBatch& batch);

  nn::PolicyNet& net() { return *net_; }
  const nn::PolicyNet& net() const { return *net_; }
  Adam& optimizer() { return adam_; }
  const Adam& optimizer() const { return adam_; }
  // The minibatch-shuffling stream: a checkpoint saves and restores it, so that a resumed run
  // shuffles exactly as the uninterrupted one would have.
  Rng& rng() { return rng_; }
  const Rng& rng() const { return rng_; }
  // The reward normalisation's statistics (unused without ppo.normalize_reward): saved and
  // restored by checkpoints like the shuffling stream.
  ReturnScale& return_scale() { return return_scale_; }
  const ReturnScale& return_scale() const { return return_scale_; }
  const PpoConfig& config() const { return cfg_; }
  uint64_t version() const { return version_; }
  int64_t env_steps() const { return env_steps_; }
  // For resuming from a checkpoint.
  void Restore(uint64_t version, int64_t env_steps) {
    version_ = version;
    env_steps_ = env_steps;
  }

 private:
  // Runs the epochs; returns an empty string or why the update must be abandoned.
  std::string RunEpochs(const RolloutBatch& batch, const Advantages& adv, float lr, UpdateStats* stats);

  PpoConfig cfg_;
  PpoLossConfig loss_cfg_;
  StepSchedule schedule_;
  nn::PolicyNet* net_;
  Adam adam_;
  Rng rng_;
  ReturnScale return_scale_;
  uint64_t version_ = 0;
  int64_t env_steps_ = 0;
  Minibatch mb_;                                   // reused between minibatches
  std::vector<float> dlogits_, dvalues_;           // [N, A], [N]
  std::vector<float> saved_params_, saved_m_, saved_v_;  // rollback copies
};

// 1 - Var(returns - values) / Var(returns); 0 when the returns do not vary.
double ExplainedVariance(const std::vector<float>& values, const std::vector<float>& returns);

}  // namespace qs

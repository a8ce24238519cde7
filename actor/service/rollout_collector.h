// RolloutCollector: runs a policy in a BatchedEnv and fills RolloutBatches for PPO.
//
// Each Collect(batch) continues every env's episode where the last call stopped (LSTM state,
// current observation, episode-start flag), acts for batch->steps steps with PolicyNet::Act
// (sampling), and records what RolloutBatch asks for (common/rollout/rollout_batch.h): the
// observation acted on, episode-start flags, the LSTM state entering each sequence, action,
// behaviour log-probability and value, reward, terminated/truncated, V(final observation) for
// truncated episodes (with the state after the step, before the reset), and the bootstrap
// value after the last step. Finished episodes are reported as FinishedEpisodes.
// Not thread-safe; the env stepping inside is parallel (BatchedEnv's pool).
#pragma once

#include <cstdint>
#include <vector>

#include "actor/env/batched_env.h"
#include "common/nn/policy_net.h"
#include "common/random.h"
#include "common/rollout/rollout_batch.h"

namespace qs {

struct FinishedEpisode {
  int env = 0;
  uint64_t seed = 0;
  int steps = 0;
  double episode_return = 0;
  bool success = false;
  int success_step = -1;   // step at which H_mu fell below beta, -1 if never
  double final_entropy = 1;  // H_mu at the last step
  int invalid_actions = 0;
  std::vector<Pose> poses;  // after the reset and after every step
};

class RolloutCollector {
 public:
  // envs and net must outlive the collector; net's image size and action-vector size must match
  // the envs' observations (std::invalid_argument otherwise).
  RolloutCollector(BatchedEnv* envs, nn::PolicyNet* net, uint64_t seed);

  // batch must be Allocate()d for envs->size() envs and the net's LSTM width.
  void Collect(RolloutBatch* batch, std::vector<FinishedEpisode>* finished);

 private:
  struct Running {
    double ret = 0;
    int invalid = 0;
    int steps = 0;
    int success_step = -1;
    std::vector<Pose> poses;
  };
  void Act(RolloutBatch* batch, int64_t t);
  bool Record(const StepResult& res, int e, int64_t t, RolloutBatch* batch, std::vector<FinishedEpisode>* finished);
  // Values of the given observations, each with its own (h, c) (copied; nothing advances).
  void Values(const std::vector<const Observation*>& obs, const std::vector<int>& envs, const std::vector<uint8_t>& starts,
              float* out);

  BatchedEnv* envs_;
  nn::PolicyNet* net_;
  Rng rng_;
  int k_, h_size_, s_, v_;
  std::vector<const Observation*> obs_;
  std::vector<uint8_t> start_;
  std::vector<float> h_, c_;
  std::vector<Running> running_;
  // Scratch.
  std::vector<float> av_;
  std::vector<int32_t> actions_;
  std::vector<float> logp_, value_;
  std::vector<uint8_t> packed_;
  std::vector<float> packed_av_, vh_, vc_, vvalue_;
  std::vector<int32_t> vaction_;
  std::vector<float> vlogp_;
};

}  // namespace qs

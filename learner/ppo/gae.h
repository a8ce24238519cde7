// Generalised advantage estimation (Schulman et al. 2016) over a RolloutBatch:
//   δ_t = r_t + γ V_next - V_t,   A_t = δ_t + γ λ c_t A_{t+1},   R_t = A_t + V_t
// where V_next is 0 after a terminated step, truncation_value after a truncated one,
// bootstrap_value after the batch's last step, V_{t+1} otherwise; and c_t = 0 when step t ended
// the episode (either way), so advantages never leak across episodes. Rewards are multiplied by
// reward_scale first (ppo.normalize_reward, return_scale.h); the values are the critic's, already
// in those units.
#pragma once

#include <vector>

#include "common/rollout/rollout_batch.h"

namespace qs {

struct Advantages {
  std::vector<float> advantages;  // [E, T]
  std::vector<float> returns;     // [E, T] value targets
};

Advantages ComputeGae(const RolloutBatch& batch, double gamma, double lambda, double reward_scale = 1.0);

}  // namespace qs

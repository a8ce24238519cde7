// A rollout batch filled with random but well-formed data, for timing PPO updates: the update's
// cost does not depend on the values, only on the shapes.
#pragma once

#include "common/random.h"
#include "common/rollout/rollout_batch.h"

namespace qs::bench {

inline void FillRandomBatch(RolloutBatch* b, Rng& rng) {
  for (auto& v : b->obs) v = static_cast<uint8_t>(rng.NextU64());
  for (auto& v : b->action_vec) v = static_cast<float>(rng.Uniform());
  for (auto& v : b->actions) v = static_cast<int32_t>(rng.Below(6));
  for (auto& v : b->logp) v = -1.79f;
  for (auto& v : b->values) v = static_cast<float>(rng.Uniform(-1, 1));
  for (auto& v : b->rewards) v = static_cast<float>(rng.Uniform(-0.1, 0.5));
  for (int64_t e = 0; e < b->envs; ++e) b->episode_start[b->row(e, 0)] = 1;
  b->truncated[b->row(0, b->steps - 1)] = 1;
}

}  // namespace qs::bench

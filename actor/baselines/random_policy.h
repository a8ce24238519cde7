// Random baseline (thesis §5.2): every step an action drawn uniformly from the 6 actions,
// independently of the observation. Invalid actions are possible (and counted by the env).
// One RandomPolicy per episode stream; deterministic given its seed. Not thread-safe.
#pragma once

#include <cstdint>

#include "common/random.h"

namespace qs {

class RandomPolicy {
 public:
  explicit RandomPolicy(uint64_t seed) : rng_(seed) {}
  // An action in [0, kNumActions), each with probability 1/6.
  int Act();

 private:
  Rng rng_;
};

// The seed of the random policy's stream for the episode on world `world_seed`, so that an
// episode's actions depend on its world seed only (not on which thread or in which order it ran).
uint64_t RandomPolicySeed(uint64_t world_seed);

}  // namespace qs

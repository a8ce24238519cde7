#include "actor/baselines/random_policy.h"

#include "actor/env/observation.h"

namespace qs {

int RandomPolicy::Act() { return static_cast<int>(rng_.Below(kNumActions)); }

uint64_t RandomPolicySeed(uint64_t world_seed) { return DeriveSeed(world_seed, /*stream=*/0x7a4d); }

}  // namespace qs

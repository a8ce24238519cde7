// Validation of the ppo section of a run config (proto/ppo_config.proto). In common because
// actors check a learner's run config too (the rollout shape follows from it).
#pragma once

#include "proto/ppo_config.pb.h"

namespace qs {

// ConfigError naming the first field out of range, or the fields whose shapes do not fit
// together (n_steps and minibatch_size multiples of seq_len, the batch a multiple of the
// minibatch).
void ValidatePpo(const PpoConfig& cfg);

}  // namespace qs

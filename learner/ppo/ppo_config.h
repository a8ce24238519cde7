// Range checks for PpoConfig (proto/config.proto) and its conversion into the pieces that use it.
#pragma once

#include "learner/optim/adam.h"
#include "learner/optim/schedule.h"
#include "learner/ppo/ppo_loss.h"
#include "proto/config.pb.h"

namespace qs {

// ConfigError naming the first field out of range, or the fields whose shapes do not fit
// together (n_steps and minibatch_size multiples of seq_len, the batch a multiple of the
// minibatch).
void ValidatePpo(const PpoConfig& cfg);

PpoLossConfig LossConfigFromProto(const PpoConfig& cfg);
AdamConfig AdamConfigFromProto(const PpoConfig& cfg);
StepSchedule ScheduleFromProto(const PpoConfig& cfg);

}  // namespace qs

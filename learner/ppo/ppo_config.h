// Conversions of PpoConfig (proto/ppo_config.proto) into the pieces of the learner that use it.
#pragma once

#include "learner/optim/adam.h"
#include "learner/optim/schedule.h"
#include "learner/ppo/ppo_loss.h"
#include "proto/ppo_config.pb.h"

namespace qs {

// The validation of PpoConfig (ValidatePpo) is in common/config/ppo_config.h, beside the other
// sections'; these are the conversions into what the learner's parts take.

PpoLossConfig LossConfigFromProto(const PpoConfig& cfg);
AdamConfig AdamConfigFromProto(const PpoConfig& cfg);
StepSchedule ScheduleFromProto(const PpoConfig& cfg);

}  // namespace qs

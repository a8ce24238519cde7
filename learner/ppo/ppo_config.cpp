#include "learner/ppo/ppo_config.h"

#include <cstdint>

#include "common/config/text_config.h"

namespace qs {

PpoLossConfig LossConfigFromProto(const PpoConfig& c) {
  return {c.clip_range(), c.vf_coef(), c.ent_coef(), c.normalize_advantage()};
}

AdamConfig AdamConfigFromProto(const PpoConfig& c) { return {c.adam_beta1(), c.adam_beta2(), c.adam_eps()}; }

StepSchedule ScheduleFromProto(const PpoConfig& c) {
  return {c.learning_rate(), c.learning_rate_late(), c.lr_drop_steps()};
}

}  // namespace qs

// One validation of a whole run config (proto/config.proto RunConfig): every section's own ranges
// and the rules that relate sections. Every binary, the actor's check of a learner's run config,
// the in-process trainer and the presets test call this one function, so a config that one of
// them accepts, all of them accept.
#pragma once

#include <cstdint>

#include "common/config/config_fwd.h"

namespace qs {

// ConfigError naming the first bad field; for a rule between sections the message names both
// fields ("network.image_size = 64 ... must equal env.maps.size_px = 84"). The scenario is checked
// as resolved (ResolveScenario: the preset's fields filled in).
void ValidateRunConfig(const RunConfig& cfg);

// The thesis's protocol evaluates on the first 200 worlds of the evaluation range (seeds 1-200).
inline constexpr uint64_t kProtocolEpisodes = 200;

// The seed ranges alone: evaluation seeds [eval_base, eval_base + eval_range) and training seeds
// from train_base on must not overlap (ConfigError naming seeds.train_base); the validation
// worlds [validation_base, + validation_range) must miss the protocol's 200 evaluation worlds and
// end at or below train_base (ConfigError naming seeds.validation_base).
void ValidateSeeds(const SeedConfig& seeds);

}  // namespace qs

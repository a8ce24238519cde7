// Scenario presets and validation (thesis §4.3, §5.1).
#pragma once

#include <string>
#include <vector>

#include "proto/env_config.pb.h"

namespace qs {

// The preset names: "single-room" (1 room, 8 boxes), "multi-room" (4 rooms, 4 boxes),
// "varying-doorway" (4 rooms, 4 boxes, half-blocked doorways).
const std::vector<std::string>& ScenarioPresetNames();

// A scenario config for a preset name, all other fields at their defaults.
// ConfigError naming the allowed presets if the name is unknown.
ScenarioConfig ScenarioPreset(const std::string& name);

// Fills the fields the preset owns (n_rooms, n_boxes, varying_doorways) where cfg leaves them
// unset, then validates. A config without a preset is used as it is ("custom").
ScenarioConfig ResolveScenario(const ScenarioConfig& cfg);

// ConfigError naming the first field out of range, or the fields that contradict each other.
void ValidateScenario(const ScenarioConfig& cfg);

}  // namespace qs

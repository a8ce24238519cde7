// Validation of the env section of a run config (proto/env_config.proto, EnvConfig): what SearchEnv,
// its camera, belief map and egocentric maps require of their fields. In common so that the
// learner checks what its actors will build without linking the actor library.
#pragma once

#include "proto/env_config.pb.h"

namespace qs {

// What the env offers a policy, fixed by the POMDP (actor/env/observation.h names their parts):
// six discrete actions, and an action vector of their one-hot, a start token, "previous action
// valid" and the time remaining. A network must have exactly these widths.
constexpr int kEnvActions = 6;
constexpr int kEnvActionVectorSize = kEnvActions + 3;

// The depth camera renders 4x4-pixel tiles (one 16-wide ray packet each).
constexpr int kCameraTile = 4;

// ConfigError if the camera fields are out of range (width/height multiples of 4 and of pool).
void ValidateCamera(const CameraConfig& cfg);
// ConfigError naming the first belief field out of range.
void ValidateBelief(const BeliefConfig& cfg);
// ConfigError naming the first map field out of range.
void ValidateMaps(const MapConfig& cfg);
// ConfigError naming the first bad field of the env config (camera, belief, maps, drone, reward,
// budget).
void ValidateEnv(const EnvConfig& cfg);

}  // namespace qs

// The policy's observation (thesis §3.2.1, docs/design.md §3) and the action set (§3.2.2).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "common/config/env_config.h"
#include "common/config/observation_inputs.h"

namespace qs {

// Discrete actions. Forward moves horizontally along the heading; yaw left is counter-clockwise
// seen from above.
enum Action : int { kForward = 0, kUp = 1, kDown = 2, kYawLeft = 3, kYawRight = 4, kNothing = 5 };
inline constexpr int kNumActions = kEnvActions;  // common/config/env_config.h
std::string_view ActionName(int action);

// Action vector layout: [0, 6) one-hot previous action, 6 start token (no action yet),
// 7 previous action was valid (1 at the start), 8 time remaining as a fraction of the budget.
inline constexpr int kActionVectorSize = kEnvActionVectorSize;
inline constexpr int kStartToken = 6;
inline constexpr int kPrevValid = 7;
inline constexpr int kTimeRemaining = 8;

// Three size x size uint8 images and the action vector; uint8 on the wire and on disk, scaled to
// [0, 1] floats by the network.
//   depth:      z-depth average-pooled to size x size, 0..255 = 0..depth_max metres (saturating)
//   local_map:  egocentric entropy 0..255 = 0..1 bit, local_extent metres across
//   global_map: egocentric entropy, the whole floor visible at any pose
struct Observation {
  int size = 0;
  std::vector<uint8_t> depth, local_map, global_map;
  std::array<float, kActionVectorSize> action_vector{};

  void Resize(int s) {
    size = s;
    depth.assign(static_cast<size_t>(s) * s, 0);
    local_map.assign(static_cast<size_t>(s) * s, 0);
    global_map.assign(static_cast<size_t>(s) * s, 0);
  }
};

// The observation as the network reads it: the images `inputs` reads, in image order, into
// planes [inputs.channels(), size, size], and the whole action vector into action_vector
// [kActionVectorSize] (chunks carry it even when the network does not read it).
void PackObservation(const Observation& o, const ObservationInputs& inputs, uint8_t* planes, float* action_vector);

}  // namespace qs

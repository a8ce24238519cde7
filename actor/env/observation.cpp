#include "actor/env/observation.h"

#include <algorithm>
#include <cstring>

namespace qs {

std::string_view ActionName(int action) {
  static constexpr std::string_view kNames[kNumActions] = {"forward", "up", "down", "yaw_left", "yaw_right", "nothing"};
  return action >= 0 && action < kNumActions ? kNames[action] : "unknown";
}

void PackObservation(const Observation& o, const ObservationInputs& inputs, uint8_t* planes, float* action_vector) {
  const size_t plane = static_cast<size_t>(o.size) * o.size;
  const std::vector<uint8_t>* images[ObservationInputs::kImages] = {&o.depth, &o.local_map, &o.global_map};
  for (int k = 0; k < ObservationInputs::kImages; ++k) {
    if (!inputs.image[k]) continue;
    std::memcpy(planes, images[k]->data(), plane);
    planes += plane;
  }
  std::copy(o.action_vector.begin(), o.action_vector.end(), action_vector);
}

}  // namespace qs

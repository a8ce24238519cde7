#include "common/config/observation_inputs.h"

namespace qs {

const char* const kImageNames[ObservationInputs::kImages] = {"depth", "local", "global"};

ObservationInputs ObservationInputs::From(const NetworkConfig& c) {
  ObservationInputs in;
  in.image[0] = c.use_depth();
  in.image[1] = c.use_local_map();
  in.image[2] = c.use_global_map();
  in.action_vector = c.use_action_vector();
  return in;
}

}  // namespace qs

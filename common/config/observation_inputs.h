// Which parts of the observation a run's network reads (NetworkConfig.use_*, the ablation study
// of thesis §5.3). One value for both roles: the network builds a branch only for what is on,
// the actors render only those images, and chunks carry only those planes.
#pragma once

#include "proto/network_config.pb.h"

namespace qs {

struct ObservationInputs {
  static constexpr int kImages = 3;  // depth, local entropy map, global entropy map, in this order
  bool image[kImages] = {true, true, true};
  bool action_vector = true;

  static ObservationInputs From(const NetworkConfig& cfg);

  bool depth() const { return image[0]; }
  bool local_map() const { return image[1]; }
  bool global_map() const { return image[2]; }
  // Images read: the planes of a packed observation [channels, S, S], in image order.
  int channels() const { return image[0] + image[1] + image[2]; }
  bool full() const { return channels() == kImages && action_vector; }
};

// The names of the images, as in layouts and pictures: "depth", "local", "global".
extern const char* const kImageNames[ObservationInputs::kImages];

}  // namespace qs

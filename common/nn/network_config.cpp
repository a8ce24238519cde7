#include "common/nn/network_config.h"

#include "common/config.h"

namespace qs::nn {

void ValidateNetwork(const NetworkConfig& c) {
  // 36 is the smallest image for which 8x8/4, 4x4/2 and 3x3/1 leave at least one pixel.
  RequireRange("network.image_size", c.image_size(), 36, 1024);
  RequireRange("network.conv1_channels", c.conv1_channels(), 1, 1024);
  RequireRange("network.conv2_channels", c.conv2_channels(), 1, 1024);
  RequireRange("network.conv3_channels", c.conv3_channels(), 1, 1024);
  RequireRange("network.encoder_features", c.encoder_features(), 1, 8192);
  RequireRange("network.action_vector_size", c.action_vector_size(), 1, 1024);
  RequireRange("network.action_features", c.action_features(), 1, 8192);
  RequireRange("network.lstm_hidden", c.lstm_hidden(), 1, 8192);
  RequireRange("network.head_hidden", c.head_hidden(), 1, 8192);
  RequireRange("network.n_actions", c.n_actions(), 2, 1024);
}

PolicyNetConfig FromProto(const NetworkConfig& c) {
  ValidateNetwork(c);
  PolicyNetConfig p;
  p.image_size = c.image_size();
  p.conv1_channels = c.conv1_channels();
  p.conv2_channels = c.conv2_channels();
  p.conv3_channels = c.conv3_channels();
  p.encoder_features = c.encoder_features();
  p.action_vector_size = c.action_vector_size();
  p.action_features = c.action_features();
  p.lstm_hidden = c.lstm_hidden();
  p.head_hidden = c.head_hidden();
  p.n_actions = c.n_actions();
  p.init_seed = c.init_seed();
  return p;
}

}  // namespace qs::nn

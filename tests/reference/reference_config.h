// The reduced-width network of the PyTorch golden file: the thesis architecture and 84x84 images,
// narrow layers (28,107 parameters) so that the committed file stays small.
#pragma once

#include <vector>

#include "common/nn/network_config.h"

namespace qs::testing {

inline nn::PolicyNetConfig ReferenceConfig() {
  nn::PolicyNetConfig c;
  c.image_size = 84;
  c.conv1_channels = 4;
  c.conv2_channels = 8;
  c.conv3_channels = 8;
  c.encoder_features = 16;
  c.action_vector_size = 9;
  c.action_features = 8;
  c.lstm_hidden = 16;
  c.head_hidden = 8;
  c.n_actions = 6;
  c.init_seed = 7;
  return c;
}

// The same with the thesis's network read as Stable-Baselines3 builds it (docs/network.md): a
// first head layer and the critic's own LSTM (tests/reference/golden_policy_sb3.bin).
inline nn::PolicyNetConfig ReferenceSb3Config() {
  nn::PolicyNetConfig c = ReferenceConfig();
  c.head_hidden_first = 12;
  c.critic_lstm = true;
  return c;
}

// The SB3 network without the depth branch (NetworkConfig.use_depth false; the depth ablation of
// thesis §5.3, tests/reference/golden_policy_no_depth.bin).
inline nn::PolicyNetConfig ReferenceNoDepthConfig() {
  nn::PolicyNetConfig c = ReferenceSb3Config();
  c.inputs.image[0] = false;
  return c;
}

// In the order of CONFIG_FIELDS in torch_policy.py.
inline std::vector<int64_t> ConfigVector(const nn::PolicyNetConfig& c) {
  return {c.image_size,         c.conv1_channels,  c.conv2_channels, c.conv3_channels,
          c.encoder_features,   c.action_vector_size, c.action_features, c.lstm_hidden,
          c.head_hidden,        c.n_actions,       static_cast<int64_t>(c.init_seed),
          c.head_hidden_first,  c.critic_lstm ? 1 : 0, c.inputs.depth(), c.inputs.local_map(),
          c.inputs.global_map(), c.inputs.action_vector};
}

}  // namespace qs::testing

#include "common/nn/network_config.h"

#include "common/config/text_config.h"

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
  RequireRange("network.head_hidden_first", c.head_hidden_first(), 0, 8192);
  Require(!(c.critic_lstm() && c.critic_detached()), "network.critic_detached", c.critic_detached(),
          "excludes network.critic_lstm (a critic with its own LSTM has nothing to detach from)");
  Require(c.critic_trains_encoders() || c.critic_lstm(), "network.critic_trains_encoders", "false",
          "needs network.critic_lstm (without its own LSTM the critic's gradient reaches the encoders through the "
          "shared one; network.critic_detached stops it there)");
  RequireRange("network.n_actions", c.n_actions(), 2, 1024);
  ParsePrecision("network.precision", c.precision());
  Require(c.init() == "orthogonal" || c.init() == "pytorch", "network.init", c.init(), "orthogonal or pytorch");
  Require(c.use_depth() || c.use_local_map() || c.use_global_map() || c.use_action_vector(), "network.use_depth",
          "false", "at least one of use_depth, use_local_map, use_global_map, use_action_vector must be on");
  // Each width is bounded alone, but their products are not: a run config arriving over DDS
  // could otherwise make an actor allocate terabytes (4 bytes per parameter, grads as many).
  const int64_t params = CountParameters(c);
  Require(params <= kMaxParameters, "network", std::to_string(params) + " parameters",
          "at most " + std::to_string(kMaxParameters) + " (the thesis network has 3,774,887)");
}

int64_t CountParameters(const NetworkConfig& c) {
  // Valid convolutions, as in PolicyNet: out = (in - kernel) / stride + 1.
  const int64_t s1 = (c.image_size() - 8) / 4 + 1, s2 = (s1 - 4) / 2 + 1, s3 = s2 - 2;
  const int64_t c1 = c.conv1_channels(), c2 = c.conv2_channels(), c3 = c.conv3_channels();
  const int64_t F = c.encoder_features(), E = c.action_features(), V = c.action_vector_size();
  const int64_t H = c.lstm_hidden(), Hh = c.head_hidden(), P = c.head_hidden_first(), A = c.n_actions();
  const int64_t encoder = c1 * 64 + c1 + c2 * 16 * c1 + c2 + c3 * 9 * c2 + c3 + F * c3 * s3 * s3 + F;
  // Only the observation parts that are read have a branch (the switches).
  const ObservationInputs in = ObservationInputs::From(c);
  const int64_t images = in.channels(), action = in.action_vector ? E * V + E : 0;
  const int64_t lstm = 4 * H * (images * F + (in.action_vector ? E : 0)) + 4 * H * H + 8 * H;
  const int64_t head_in = P > 0 ? P : H;                              // what the head_hidden layer reads
  const int64_t head_first = P > 0 ? 2 * (P * H + P) : 0;            // actor and critic
  return images * encoder + action + lstm * (c.critic_lstm() ? 2 : 1) + head_first + 2 * (Hh * head_in + Hh) +
         A * Hh + A + Hh + 1;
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
  p.head_hidden_first = c.head_hidden_first();
  p.critic_lstm = c.critic_lstm();
  p.critic_detached = c.critic_detached();
  p.critic_trains_encoders = c.critic_trains_encoders();
  p.n_actions = c.n_actions();
  p.init_seed = c.init_seed();
  p.init = c.init() == "pytorch" ? PolicyNetConfig::Init::kPytorch : PolicyNetConfig::Init::kOrthogonal;
  p.inputs = ObservationInputs::From(c);
  p.precision = ParsePrecision("network.precision", c.precision());
  const auto& parts = c.bf16_parts();
  p.bf16_parts = {parts.encoders(),   parts.lstm_input(), parts.lstm_recurrent(),
                  parts.actor_head(), parts.critic(),     parts.weight_gradients()};
  return p;
}

}  // namespace qs::nn

// The shape of PolicyNet, as plain values, and its conversion from the NetworkConfig message.
#pragma once

#include <cstdint>

#include "common/config/observation_inputs.h"
#include "common/nn/precision.h"
#include "proto/network_config.pb.h"

namespace qs::nn {

struct PolicyNetConfig {
  int64_t image_size = 84;        // S: each of the three images is S x S
  int64_t conv1_channels = 32;    // 8x8 stride 4
  int64_t conv2_channels = 64;    // 4x4 stride 2
  int64_t conv3_channels = 64;    // 3x3 stride 1
  int64_t encoder_features = 256; // F: FC after each CNN
  int64_t action_vector_size = 9; // V
  int64_t action_features = 64;   // E: action-vector embedding
  int64_t lstm_hidden = 256;      // H
  int64_t head_hidden = 64;       // actor and critic hidden width (the last hidden layer)
  int64_t head_hidden_first = 0;  // P: a first hidden layer in each head before head_hidden, 0 none
  bool critic_lstm = false;       // the critic has its own LSTM (state per env [h_actor, h_critic])
  bool critic_detached = false;   // the critic reads the LSTM's output; no value gradient into it
  bool critic_trains_encoders = true;  // with critic_lstm: false drops the critic LSTM's input gradient
  int64_t n_actions = 6;          // A
  uint64_t init_seed = 1;
  enum class Init { kOrthogonal, kPytorch } init = Init::kOrthogonal;  // network.init
  ObservationInputs inputs;       // which observation parts have a branch (all, but in ablations)
  Precision precision = Precision::kFp32;  // of the matrix products (common/nn/precision.h)
  Bf16Parts bf16_parts;                    // with bf16: the parts whose products are bf16

  static constexpr int kImages = ObservationInputs::kImages;  // depth, local map, global map
  // LSTM input: the encodings of the images read and the action embedding if it is read (832 for
  // the thesis network).
  int64_t concat_features() const {
    return inputs.channels() * encoder_features + (inputs.action_vector ? action_features : 0);
  }
  // Width of the recurrent state an env carries between steps (h and c each): H, or 2H with a
  // critic LSTM. Every h/c buffer outside the network (actors, chunks, batches) has this width.
  int64_t state_size() const { return critic_lstm ? 2 * lstm_hidden : lstm_hidden; }
};

// Checks ranges (ConfigError naming the field), including that the image survives the three
// convolutions (image_size >= 36).
// Also bounds the parameter count by kMaxParameters.
void ValidateNetwork(const NetworkConfig& cfg);

// PolicyNet's parameter count for cfg, computed without building it (widths within range).
int64_t CountParameters(const NetworkConfig& cfg);
constexpr int64_t kMaxParameters = int64_t{1} << 26;  // 256 MiB of floats

// Validates and converts.
PolicyNetConfig FromProto(const NetworkConfig& cfg);

}  // namespace qs::nn

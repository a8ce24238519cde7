#include "common/config/run_config.h"

#include <cstdint>
#include <limits>
#include <string>

#include "common/config/env_config.h"
#include "common/config/ppo_config.h"
#include "common/config/scenario.h"
#include "common/config/storage_config.h"
#include "common/config/text_config.h"
#include "common/nn/network_config.h"
#include "common/transport/transport_config.h"
#include "proto/config.pb.h"

namespace qs {

void ValidateSeeds(const SeedConfig& s) {
  RequireRange<uint64_t>("seeds.eval_range", s.eval_range(), 1, std::numeric_limits<uint64_t>::max() - s.eval_base());
  Require(s.train_base() >= s.eval_base() + s.eval_range(), "seeds.train_base", s.train_base(),
          "must lie above the evaluation range (seeds.eval_base + seeds.eval_range = " +
              std::to_string(s.eval_base() + s.eval_range()) + ")");
  // The validation worlds lie inside the evaluation range (which is 100000 wide) but clear of the
  // 200 worlds the thesis's protocol evaluates on, and below the training worlds.
  RequireRange<uint64_t>("seeds.validation_range", s.validation_range(), 1, 1000000);
  const uint64_t v0 = s.validation_base(), v1 = v0 + s.validation_range();
  Require(v0 >= s.eval_base() + kProtocolEpisodes || v1 <= s.eval_base(), "seeds.validation_base", v0,
          "must not overlap the evaluation worlds " + std::to_string(s.eval_base()) + ".." +
              std::to_string(s.eval_base() + kProtocolEpisodes - 1));
  Require(v1 <= s.train_base(), "seeds.validation_base", v0,
          "+ seeds.validation_range must not reach the training worlds (seeds.train_base = " +
              std::to_string(s.train_base()) + ")");
}

namespace {

// "a.b = 3" for the message of a rule between two fields.
template <typename T>
std::string Named(const char* field, T value) {
  return std::string(field) + " = " + std::to_string(value);
}

// The rules that relate sections: each names both fields.
void ValidateAcrossSections(const RunConfig& c) {
  const NetworkConfig& net = c.network();
  Require(net.image_size() == c.env().maps().size_px(), "network.image_size", net.image_size(),
          "must equal " + Named("env.maps.size_px", c.env().maps().size_px()) +
              " (the network reads the observation at its size)");
  Require(net.n_actions() == kEnvActions, "network.n_actions", net.n_actions(),
          "must equal the env's " + std::to_string(kEnvActions) + " actions");
  Require(net.action_vector_size() == kEnvActionVectorSize, "network.action_vector_size", net.action_vector_size(),
          "must equal the env's action vector size " + std::to_string(kEnvActionVectorSize) +
              " (one-hot of the actions, start token, previous valid, time remaining)");
}

}  // namespace

void ValidateRunConfig(const RunConfig& cfg) {
  ValidateRunId(cfg.run_id());
  ResolveScenario(cfg.scenario());
  ValidateEnv(cfg.env());
  ValidateSeeds(cfg.seeds());
  nn::ValidateNetwork(cfg.network());
  ValidatePpo(cfg.ppo());
  ValidateTransport(cfg.transport());
  ValidateStorage(cfg.storage());
  ValidateAcrossSections(cfg);
}

}  // namespace qs

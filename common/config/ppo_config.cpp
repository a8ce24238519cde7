#include "common/config/ppo_config.h"

#include <cstdint>

#include "common/config/text_config.h"

namespace qs {

void ValidatePpo(const PpoConfig& c) {
  RequireRange("ppo.learning_rate", c.learning_rate(), 0.0f, 1.0f);
  RequireRange("ppo.learning_rate_late", c.learning_rate_late(), 0.0f, 1.0f);
  RequireRange<int64_t>("ppo.lr_drop_steps", c.lr_drop_steps(), 0, INT64_MAX);
  RequireRange("ppo.gamma", c.gamma(), 0.0f, 1.0f);
  RequireRange("ppo.gae_lambda", c.gae_lambda(), 0.0f, 1.0f);
  RequireRange("ppo.clip_range", c.clip_range(), 1e-6f, 10.0f);
  RequireRange("ppo.n_epochs", c.n_epochs(), 1, 1000);
  RequireRange("ppo.n_steps", c.n_steps(), 1, 1 << 20);
  RequireRange("ppo.n_envs", c.n_envs(), 1, 1 << 16);
  RequireRange("ppo.minibatch_size", c.minibatch_size(), 1, 1 << 24);
  RequireRange("ppo.seq_len", c.seq_len(), 1, 1 << 16);
  RequireRange("ppo.ent_coef", c.ent_coef(), 0.0f, 100.0f);
  RequireRange("ppo.vf_coef", c.vf_coef(), 0.0f, 100.0f);
  RequireRange("ppo.max_grad_norm", c.max_grad_norm(), 1e-9f, 1e9f);
  RequireRange("ppo.adam_eps", c.adam_eps(), 1e-12f, 1.0f);
  RequireRange("ppo.adam_beta1", c.adam_beta1(), 0.0f, 0.999999f);
  RequireRange("ppo.adam_beta2", c.adam_beta2(), 0.0f, 0.999999f);
  RequireRange<int64_t>("ppo.total_steps", c.total_steps(), 1, INT64_MAX);
  Require(c.n_steps() % c.seq_len() == 0, "ppo.n_steps", c.n_steps(),
          "must be a multiple of ppo.seq_len = " + std::to_string(c.seq_len()));
  Require(c.minibatch_size() % c.seq_len() == 0, "ppo.minibatch_size", c.minibatch_size(),
          "must be a multiple of ppo.seq_len = " + std::to_string(c.seq_len()));
  const int64_t batch = int64_t{c.n_envs()} * c.n_steps();
  Require(batch % c.minibatch_size() == 0, "ppo.minibatch_size", c.minibatch_size(),
          "must divide ppo.n_envs x ppo.n_steps = " + std::to_string(batch));
}

}  // namespace qs

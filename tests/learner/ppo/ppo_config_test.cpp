// PpoConfig and NetworkConfig: Table 4.1 / Table 3.1 defaults and the validation messages.
#include "common/config/ppo_config.h"
#include "learner/ppo/ppo_config.h"

#include <gtest/gtest.h>

#include "common/config/text_config.h"
#include "common/nn/network_config.h"
#include "proto/config.pb.h"

namespace qs {
namespace {

TEST(PpoConfigTest, DefaultsAreTable41) {
  const RunConfig run;
  const PpoConfig& c = run.ppo();
  EXPECT_FLOAT_EQ(c.learning_rate(), 2.5e-4f);
  EXPECT_FLOAT_EQ(c.learning_rate_late(), 1.0e-4f);
  EXPECT_EQ(c.lr_drop_steps(), 2500000);
  EXPECT_FLOAT_EQ(c.gamma(), 0.99f);
  EXPECT_FLOAT_EQ(c.clip_range(), 0.2f);
  EXPECT_FLOAT_EQ(c.gae_lambda(), 0.95f);
  EXPECT_EQ(c.n_epochs(), 2);
  EXPECT_EQ(c.n_steps(), 512);
  EXPECT_EQ(c.minibatch_size(), 1024);
  EXPECT_FLOAT_EQ(c.ent_coef(), 0.01f);
  EXPECT_FLOAT_EQ(c.vf_coef(), 0.5f);
  EXPECT_FLOAT_EQ(c.max_grad_norm(), 0.5f);
  EXPECT_FLOAT_EQ(c.adam_eps(), 1e-5f);
  EXPECT_EQ(c.n_envs(), 16);
  EXPECT_EQ(c.total_steps(), 10000000);
  EXPECT_NO_THROW(ValidatePpo(c));
  const nn::PolicyNetConfig net = nn::FromProto(run.network());
  EXPECT_EQ(net.concat_features(), 832);
  EXPECT_EQ(net.lstm_hidden, 256);
}

TEST(PpoConfigTest, ErrorsNameTheField) {
  RunConfig run;
  ApplyOverride("ppo.clip_range=-1", &run);
  try {
    ValidatePpo(run.ppo());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ppo.clip_range = -1 is out of range"), std::string::npos) << e.what();
  }
  RunConfig shapes;
  ApplyOverride("ppo.seq_len=100", &shapes);
  try {
    ValidatePpo(shapes.ppo());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ppo.n_steps = 512: must be a multiple of ppo.seq_len = 100"),
              std::string::npos)
        << e.what();
  }
  RunConfig net;
  ApplyOverride("network.image_size=20", &net);
  EXPECT_THROW(nn::ValidateNetwork(net.network()), ConfigError);
}

// network.bf16_parts: every part bf16 by default; each --set reaches its own field of the
// network's shape, and nothing else.
TEST(PpoConfigTest, Bf16PartsDefaultOnAndEachOverrideReachesItsPart) {
  const nn::Bf16Parts all = nn::FromProto(RunConfig().network()).bf16_parts;
  for (const bool on : {all.encoders, all.lstm_input, all.lstm_recurrent, all.actor_head, all.critic,
                        all.weight_gradients})
    EXPECT_TRUE(on);
  const char* names[] = {"encoders", "lstm_input", "lstm_recurrent", "actor_head", "critic", "weight_gradients"};
  for (int i = 0; i < 6; ++i) {
    RunConfig run;
    ApplyOverride(std::string("network.bf16_parts.") + names[i] + "=false", &run);
    const nn::Bf16Parts p = nn::FromProto(run.network()).bf16_parts;
    const bool got[] = {p.encoders, p.lstm_input, p.lstm_recurrent, p.actor_head, p.critic, p.weight_gradients};
    for (int j = 0; j < 6; ++j) EXPECT_EQ(got[j], j != i) << names[i] << " off, " << names[j];
  }
  RunConfig bad;
  EXPECT_THROW(ApplyOverride("network.bf16_parts.lstm=false", &bad), ConfigError);
}

// network.init: orthogonal by default (the thesis's SB3 reading), pytorch on request, anything
// else a ConfigError naming the field and the choices.
TEST(PpoConfigTest, InitIsOrthogonalUnlessSetAndNamesTheChoices) {
  EXPECT_EQ(nn::FromProto(RunConfig().network()).init, nn::PolicyNetConfig::Init::kOrthogonal);
  RunConfig run;
  ApplyOverride("network.init=pytorch", &run);
  EXPECT_EQ(nn::FromProto(run.network()).init, nn::PolicyNetConfig::Init::kPytorch);
  ApplyOverride("network.init=xavier", &run);
  try {
    nn::ValidateNetwork(run.network());
    FAIL() << "network.init=xavier was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("network.init"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("orthogonal or pytorch"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace qs

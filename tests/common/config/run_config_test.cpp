// ValidateRunConfig: every section's ranges and each rule between sections, with a one-line
// error that names both fields.
#include "common/config/run_config.h"

#include <gtest/gtest.h>

#include <string>

#include "common/config/text_config.h"
#include "common/error.h"
#include "proto/config.pb.h"

namespace qs {
namespace {

// The ConfigError ValidateRunConfig throws for cfg, or "" if it accepts it.
std::string ErrorOf(const RunConfig& cfg) {
  try {
    ValidateRunConfig(cfg);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void ExpectNames(const std::string& error, std::initializer_list<const char*> fields) {
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(error.find('\n'), std::string::npos) << "one line: " << error;
  for (const char* f : fields) EXPECT_NE(error.find(f), std::string::npos) << "'" << f << "' not in: " << error;
}

TEST(ValidateRunConfigTest, DefaultsAndEveryScenarioPresetAreAccepted) {
  RunConfig cfg;
  EXPECT_EQ(ErrorOf(cfg), "");
  for (const char* preset : {"single-room", "multi-room", "varying-doorway"}) {
    cfg.mutable_scenario()->set_preset(preset);
    EXPECT_EQ(ErrorOf(cfg), "") << preset;
  }
}

TEST(ValidateRunConfigTest, ImageSizeMustMatchTheObservation) {
  RunConfig cfg;
  cfg.mutable_network()->set_image_size(64);
  ExpectNames(ErrorOf(cfg), {"network.image_size", "env.maps.size_px"});
  // Both changed together (camera 128 / pool 2 = maps 64 = network 64) is a valid smaller run.
  cfg.mutable_env()->mutable_maps()->set_size_px(64);
  cfg.mutable_env()->mutable_camera()->set_width(128);
  cfg.mutable_env()->mutable_camera()->set_height(128);
  EXPECT_EQ(ErrorOf(cfg), "");
}

TEST(ValidateRunConfigTest, NetworkActionsMustMatchTheEnv) {
  RunConfig cfg;
  cfg.mutable_network()->set_n_actions(5);
  ExpectNames(ErrorOf(cfg), {"network.n_actions", "6"});
  cfg.mutable_network()->set_n_actions(6);
  cfg.mutable_network()->set_action_vector_size(8);
  ExpectNames(ErrorOf(cfg), {"network.action_vector_size", "9"});
}

TEST(ValidateRunConfigTest, TrainingSeedsLieAboveTheEvaluationRange) {
  RunConfig cfg;
  cfg.mutable_seeds()->set_train_base(50000);  // inside [1, 100001)
  ExpectNames(ErrorOf(cfg), {"seeds.train_base", "seeds.eval_base", "seeds.eval_range", "100001"});
  cfg.mutable_seeds()->set_train_base(100001);
  EXPECT_EQ(ErrorOf(cfg), "");
  cfg.mutable_seeds()->set_eval_range(0);
  ExpectNames(ErrorOf(cfg), {"seeds.eval_range"});
}

TEST(ValidateRunConfigTest, ValidationWorldsMissTheProtocolsEvaluationWorldsAndTheTrainingWorlds) {
  RunConfig cfg;
  EXPECT_EQ(ErrorOf(cfg), "") << "the defaults: 60001..60200";
  cfg.mutable_seeds()->set_validation_base(150);  // 150..349 overlaps seeds 1..200
  ExpectNames(ErrorOf(cfg), {"seeds.validation_base = 150", "evaluation worlds 1..200"});
  cfg.mutable_seeds()->set_validation_base(201);
  EXPECT_EQ(ErrorOf(cfg), "") << "right after the protocol's worlds";
  cfg.mutable_seeds()->set_validation_base(999901);  // up to 1000100, past train_base 1000000
  ExpectNames(ErrorOf(cfg), {"seeds.validation_base", "seeds.train_base = 1000000"});
  cfg.mutable_seeds()->set_validation_base(60001);
  cfg.mutable_seeds()->set_validation_range(0);
  ExpectNames(ErrorOf(cfg), {"seeds.validation_range"});
}

TEST(ValidateRunConfigTest, EverySectionIsChecked) {
  // One bad field per section; each error names its field.
  const std::pair<const char*, const char*> bad[] = {
      {"run_id: \"\"", "run_id"},
      {"scenario { preset: \"two-room\" }", "scenario.preset"},
      {"env { max_steps: 0 }", "env.max_steps"},
      {"env { camera { pool: 3 } }", "env.camera"},
      {"network { lstm_hidden: 0 }", "network.lstm_hidden"},
      {"network { head_hidden_first: -1 }", "network.head_hidden_first"},
      {"ppo { seq_len: 100 }", "ppo.n_steps"},
      {"ppo { gamma: 1.5 }", "ppo.gamma"},
      {"transport { max_policy_lag: -1 }", "transport.max_policy_lag"},
      {"storage { rotate_mb: 0 }", "storage.rotate_mb"},
      {"storage { rotate_mb: 256 max_gb: 0.4 }", "storage.max_gb"},  // under two files of 256 MiB
      {"transport { obs_codec: \"lz4\" }", "transport.obs_codec"},
      {"transport { zstd_level: 22 }", "transport.zstd_level"},
      {"network { use_depth: false use_local_map: false use_global_map: false use_action_vector: false }",
       "network.use_depth"},
  };
  for (const auto& [text, field] : bad) {
    RunConfig cfg;
    ParseTextConfig(text, "test.pbtxt", &cfg);
    ExpectNames(ErrorOf(cfg), {field});
  }
}

}  // namespace
}  // namespace qs

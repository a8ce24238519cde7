// Every shipped run preset parses against the schema and builds a working env.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "actor/env/search_env.h"
#include "common/config/run_config.h"
#include "common/config/scenario.h"
#include "common/config/text_config.h"
#include "proto/config.pb.h"

namespace qs {
namespace {

TEST(RunPresetsTest, EveryShippedPresetLoadsAndRuns) {
  int found = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator("deploy/configs")) {
    if (entry.path().extension() != ".pbtxt") continue;
    ++found;
    RunConfig cfg;
    ASSERT_NO_THROW(LoadConfigFile(entry.path().string(), &cfg)) << entry.path();
    // Every section and the rules between them, as every binary checks it.
    ASSERT_NO_THROW(ValidateRunConfig(cfg)) << entry.path();
    const ScenarioConfig sc = ResolveScenario(cfg.scenario());
    // A preset in a folder is named after it too: ablations/no-depth is "ablation-no-depth".
    const std::string folder = entry.path().parent_path().filename().string();
    const std::string prefix = folder == "ablations" ? "ablation-" : folder == "thesis" ? "thesis-" : "";
    EXPECT_EQ(cfg.run_id(), prefix + entry.path().stem().string()) << "run_id should match the file name";
    SearchEnv env(sc, cfg.env(), ObservationInputs::From(cfg.network()));
    env.Reset(cfg.seeds().eval_base());
    EXPECT_FALSE(env.Step(kYawLeft).info.invalid) << entry.path();
  }
  EXPECT_EQ(found, 3 + 7 + 3);  // three scenarios, seven rows of the ablation study, the thesis's three
}

// Each ablation preset is the full policy's preset with exactly the one change its row names
// (thesis Tables 5.2 and 5.4), so the study compares like with like.
TEST(RunPresetsTest, EachAblationChangesOnlyWhatItsNameSays) {
  const std::pair<const char*, std::vector<std::string>> rows[] = {
      {"no-local-map", {"network.use_local_map=false"}},
      {"no-entropy-maps", {"network.use_local_map=false", "network.use_global_map=false"}},
      {"no-depth", {"network.use_depth=false"}},
      {"no-action-vector", {"network.use_action_vector=false"}},
      {"no-time-penalty", {"env.reward.time_penalty=0"}},
      {"no-collision-penalty", {"env.reward.collision_penalty=0"}},
  };
  RunConfig full, multi_room;
  LoadConfigFile("deploy/configs/ablations/full.pbtxt", &full);
  EXPECT_EQ(full.ppo().total_steps(), 1474560);  // the matched budget B*
  EXPECT_TRUE(ObservationInputs::From(full.network()).full());
  // The full row is the multi-room preset (its network and recipe) at that budget, without rollouts.
  LoadConfigFile("deploy/configs/multi-room.pbtxt", &multi_room);
  ApplyOverrides({"ppo.total_steps=1474560", "storage.record_rollouts=false"}, &multi_room);
  multi_room.set_run_id(full.run_id());
  EXPECT_EQ(ToTextConfig(full), ToTextConfig(multi_room));
  for (const auto& [name, changes] : rows) {
    RunConfig cfg, expected = full;
    LoadConfigFile(std::string("deploy/configs/ablations/") + name + ".pbtxt", &cfg);
    ApplyOverrides(changes, &expected);
    expected.set_run_id(cfg.run_id());
    EXPECT_EQ(ToTextConfig(cfg), ToTextConfig(expected)) << name;
  }
}

TEST(RunPresetsTest, PresetsMatchTheThesisScenarios) {
  EXPECT_EQ(ScenarioPreset("single-room").n_rooms(), 1);
  EXPECT_EQ(ScenarioPreset("single-room").n_boxes(), 8);
  EXPECT_EQ(ScenarioPreset("multi-room").n_rooms(), 4);
  EXPECT_EQ(ScenarioPreset("multi-room").n_boxes(), 4);
  EXPECT_FALSE(ScenarioPreset("multi-room").varying_doorways());
  EXPECT_TRUE(ScenarioPreset("varying-doorway").varying_doorways());
  // A preset's fields yield to explicit settings.
  ScenarioConfig sc;
  sc.set_preset("multi-room");
  sc.set_n_boxes(2);
  EXPECT_EQ(ResolveScenario(sc).n_boxes(), 2);
  EXPECT_EQ(ResolveScenario(sc).n_rooms(), 4);
  sc.set_preset("two-room");
  try {
    ResolveScenario(sc);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("scenario.preset"), std::string::npos);
  }
}

// The scenario presets train the network every shipped policy was trained with (models/), so
// that `bash deploy/run.sh` and `qs-train --config deploy/configs/NAME.pbtxt` reproduce them. The
// precision of the products is the recipe's (the next test), not the network's, and the seed of
// its initialisation is the run's (qs-train --seed writes it): both are left out.
TEST(RunPresetsTest, ScenarioPresetsTrainTheShippedPoliciesNetwork) {
  auto network_of = [](const std::string& path) {
    RunConfig cfg;
    LoadConfigFile(path, &cfg);
    cfg.mutable_network()->clear_precision();
    cfg.mutable_network()->clear_bf16_parts();
    cfg.mutable_network()->clear_init_seed();
    return cfg;
  };
  const RunConfig shipped = network_of("models/multi-room/config.pbtxt");
  ASSERT_TRUE(shipped.network().critic_lstm());  // not the proto default, which the presets once trained
  const std::string network = ToTextConfig(shipped.network());
  EXPECT_EQ(ToTextConfig(network_of("models/varying-doorway/config.pbtxt").network()), network);
  EXPECT_EQ(ToTextConfig(network_of("deploy/configs/ablations/full.pbtxt").network()), network);
  for (const char* scenario : {"single-room", "multi-room", "varying-doorway"}) {
    const RunConfig preset = network_of(std::string("deploy/configs/") + scenario + ".pbtxt");
    EXPECT_EQ(preset.scenario().preset(), scenario);
    EXPECT_EQ(ToTextConfig(preset.network()), network) << "deploy/configs/" << scenario << ".pbtxt";
  }
}

// The project's recipe (docs/training.md, "The recipe"), set in each scenario preset so that it
// does not follow the schema's defaults (Table 4.1, fp32): return scaling, measured to reach the
// thesis's results sooner in each scenario (single-room: three seeds; multi-room and
// varying-doorway: the time-to-result runs), and bf16, which learned as fp32 at matched env steps
// in each (single-room and multi-room: three seeds; multi-room and varying-doorway: the
// time-to-result runs met the thesis's row at fp32's update).
TEST(RunPresetsTest, ScenarioPresetsTakeTheRecipe) {
  for (const char* scenario : {"single-room", "multi-room", "varying-doorway"}) {
    RunConfig cfg;
    LoadConfigFile(std::string("deploy/configs/") + scenario + ".pbtxt", &cfg);
    EXPECT_TRUE(cfg.ppo().has_normalize_reward()) << scenario;
    EXPECT_TRUE(cfg.ppo().normalize_reward()) << scenario;
    EXPECT_EQ(cfg.network().precision(), "bf16") << scenario;
  }
}

// deploy/configs/thesis/ pins the thesis's recipe field by field, so that a change of the project's
// defaults (a faster recipe) leaves them the thesis's: Table 4.1's PPO, fp32, no reward scaling.
TEST(RunPresetsTest, ThesisPresetsPinTheRecipeOfTable41) {
  for (const char* scenario : {"single-room", "multi-room", "varying-doorway"}) {
    SCOPED_TRACE(scenario);
    RunConfig cfg;
    LoadConfigFile(std::string("deploy/configs/thesis/") + scenario + ".pbtxt", &cfg);
    const PpoConfig& p = cfg.ppo();
    for (const char* field : {"learning_rate", "learning_rate_late", "lr_drop_steps", "gamma", "gae_lambda",
                              "clip_range", "n_epochs", "n_steps", "n_envs", "minibatch_size", "seq_len", "ent_coef",
                              "vf_coef", "max_grad_norm", "normalize_advantage", "normalize_reward", "total_steps"}) {
      EXPECT_TRUE(p.GetReflection()->HasField(p, p.GetDescriptor()->FindFieldByName(field))) << field << " not pinned";
    }
    EXPECT_FLOAT_EQ(p.learning_rate(), 2.5e-4f);
    EXPECT_FLOAT_EQ(p.learning_rate_late(), 1.0e-4f);
    EXPECT_EQ(p.lr_drop_steps(), 2500000);
    EXPECT_FLOAT_EQ(p.gamma(), 0.99f);
    EXPECT_FLOAT_EQ(p.gae_lambda(), 0.95f);
    EXPECT_FLOAT_EQ(p.clip_range(), 0.2f);
    EXPECT_EQ(p.n_epochs(), 2);
    EXPECT_EQ(p.n_steps(), 512);
    EXPECT_EQ(p.n_envs(), 16);
    EXPECT_EQ(p.minibatch_size(), 1024);
    EXPECT_EQ(p.seq_len(), 64);
    EXPECT_FLOAT_EQ(p.ent_coef(), 0.01f);
    EXPECT_FLOAT_EQ(p.vf_coef(), 0.5f);
    EXPECT_FLOAT_EQ(p.max_grad_norm(), 0.5f);
    EXPECT_TRUE(p.normalize_advantage());
    EXPECT_FALSE(p.normalize_reward());
    EXPECT_EQ(p.total_steps(), 10000000);
    EXPECT_EQ(cfg.network().precision(), "fp32");
    EXPECT_EQ(cfg.scenario().preset(), scenario);
  }
}

}  // namespace
}  // namespace qs

// Every shipped run preset parses against the schema and builds a working env.
#include <gtest/gtest.h>

#include <filesystem>

#include "actor/env/search_env.h"
#include "common/config/run_config.h"
#include "common/config/scenario.h"
#include "common/config/text_config.h"

namespace qs {
namespace {

TEST(RunPresetsTest, EveryShippedPresetLoadsAndRuns) {
  int found = 0;
  for (const auto& entry : std::filesystem::directory_iterator("deploy/configs")) {
    if (entry.path().extension() != ".pbtxt") continue;
    ++found;
    RunConfig cfg;
    ASSERT_NO_THROW(LoadConfigFile(entry.path().string(), &cfg)) << entry.path();
    // Every section and the rules between them, as every binary checks it.
    ASSERT_NO_THROW(ValidateRunConfig(cfg)) << entry.path();
    const ScenarioConfig sc = ResolveScenario(cfg.scenario());
    EXPECT_EQ(cfg.run_id(), entry.path().stem().string()) << "run_id should match the file name";
    SearchEnv env(sc, cfg.env());
    env.Reset(cfg.seeds().eval_base());
    EXPECT_FALSE(env.Step(kYawLeft).info.invalid) << entry.path();
  }
  EXPECT_EQ(found, 3);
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

}  // namespace
}  // namespace qs

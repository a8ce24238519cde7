#include "common/config/text_config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "proto/config.pb.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

TEST(ConfigTest, ParsesTextAndKeepsDefaults) {
  RunConfig cfg;
  ParseTextConfig("run_id: \"r1\" scenario { preset: \"multi-room\" n_boxes: 6 }", "inline", &cfg);
  EXPECT_EQ(cfg.run_id(), "r1");
  EXPECT_EQ(cfg.scenario().n_boxes(), 6);
  EXPECT_FLOAT_EQ(cfg.scenario().door_width(), 1.5f);  // default, not set
  EXPECT_FALSE(cfg.scenario().has_door_width());
  EXPECT_EQ(cfg.env().max_steps(), 512);
}

TEST(ConfigTest, UnknownFieldInFileNamesLineAndField) {
  RunConfig cfg;
  try {
    ParseTextConfig("run_id: \"r1\"\nscenario { n_roms: 3 }", "preset.pbtxt", &cfg);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("preset.pbtxt"), std::string::npos) << msg;
    EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("n_roms"), std::string::npos) << msg;
  }
}

TEST(ConfigTest, OverridesNestedScalars) {
  RunConfig cfg;
  ApplyOverrides({"env.camera.width=84", "scenario.varying_doorways=true", "env.belief.l_emp=-1.5",
                  "seeds.train_base=7", "run_id=abc"},
                 &cfg);
  EXPECT_EQ(cfg.env().camera().width(), 84);
  EXPECT_TRUE(cfg.scenario().varying_doorways());
  EXPECT_FLOAT_EQ(cfg.env().belief().l_emp(), -1.5f);
  EXPECT_EQ(cfg.seeds().train_base(), 7u);
  EXPECT_EQ(cfg.run_id(), "abc");
  // Untouched siblings keep their defaults.
  EXPECT_EQ(cfg.env().camera().height(), 168);
}

TEST(ConfigTest, OverrideErrorsNameTheKey) {
  RunConfig cfg;
  auto message = [&](const std::string& assignment) {
    try {
      ApplyOverride(assignment, &cfg);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("env.camera.widht=84").find("env.camera.widht"), std::string::npos);
  EXPECT_NE(message("env.camera.widht=84").find("has no field 'widht'"), std::string::npos);
  EXPECT_NE(message("env.camera.width=eighty").find("expected an integer"), std::string::npos);
  EXPECT_NE(message("env.camera.width=99999999999").find("env.camera.width"), std::string::npos);
  EXPECT_NE(message("seeds.train_base=-1").find("non-negative"), std::string::npos);
  EXPECT_NE(message("env.belief.l_occ=nan").find("finite"), std::string::npos);
  EXPECT_NE(message("scenario.varying_doorways=yes").find("true or false"), std::string::npos);
  EXPECT_NE(message("env.camera=3").find("not the message"), std::string::npos);
  EXPECT_NE(message("run_id.x=3").find("not a message"), std::string::npos);
  EXPECT_NE(message("novalue").find("key.path=value"), std::string::npos);
  // A failed override leaves the field untouched.
  EXPECT_EQ(cfg.env().camera().width(), 168);
}

TEST(ConfigTest, LoadsFileAndReportsMissingFile) {
  const io::TempDir tmp;
  const std::filesystem::path path = tmp / "config.pbtxt";
  {
    std::ofstream out(path);
    out << "env { max_steps: 100 }\n";
  }
  RunConfig cfg;
  LoadConfigFile(path.string(), &cfg);
  EXPECT_EQ(cfg.env().max_steps(), 100);
  std::filesystem::remove(path);
  EXPECT_THROW(LoadConfigFile(path.string(), &cfg), IoError);
}

TEST(ConfigTest, RequireRangeMessageShape) {
  try {
    RequireRange("scenario.n_rooms", 0, 1, 64);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "scenario.n_rooms = 0 is out of range: allowed 1 .. 64");
  }
  EXPECT_THROW(RequireRange("x", std::nanf(""), 0.0f, 1.0f), ConfigError);
  EXPECT_NO_THROW(RequireRange("x", 0.5f, 0.0f, 1.0f));
}

}  // namespace
}  // namespace qs

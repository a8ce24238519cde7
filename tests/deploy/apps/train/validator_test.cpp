// What the validator (qs-train --eval-every) decides without running anything: which result is
// the better one, and which options are refused before a run starts.
#include "deploy/apps/train/validator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

ValidationResult R(float s256, float s512, float steps) {
  ValidationResult r;
  r.set_success_256(s256);
  r.set_success_512(s512);
  r.set_mean_steps_to_success(steps);
  return r;
}

TEST(BetterValidationTest, SuccessBy256ThenBy512ThenFewerSteps) {
  EXPECT_TRUE(BetterValidation(R(0, 0, NAN), std::nullopt)) << "the first result is the best so far";
  EXPECT_TRUE(BetterValidation(R(0.5f, 0.9f, 300), R(0.4f, 1.0f, 200))) << "t = 256 decides first";
  EXPECT_FALSE(BetterValidation(R(0.4f, 1.0f, 200), R(0.5f, 0.9f, 300)));
  EXPECT_TRUE(BetterValidation(R(0.5f, 1.0f, 300), R(0.5f, 0.9f, 200))) << "then t = 512";
  EXPECT_TRUE(BetterValidation(R(0.5f, 1.0f, 250), R(0.5f, 1.0f, 260))) << "then fewer steps";
  EXPECT_FALSE(BetterValidation(R(0.5f, 1.0f, 260), R(0.5f, 1.0f, 260))) << "a tie keeps the earlier one";
  EXPECT_FALSE(BetterValidation(R(0, 0, NAN), R(0, 0, NAN))) << "no success, no better";
  EXPECT_TRUE(BetterValidation(R(0, 0, 500), R(0, 0, NAN)));
}

TEST(ValidateValidationOptionsTest, RefusesWhatCannotBeEvaluated) {
  const io::TempDir tmp;
  RunConfig cfg;
  ValidationOptions o;
  o.bin_dir = tmp.path();  // no qs-eval there
  EXPECT_NO_THROW(ValidateValidationOptions(o, 10, cfg)) << "off: nothing to check";
  o.every = 15;
  try {
    ValidateValidationOptions(o, 10, cfg);
    FAIL() << "15 is not a multiple of 10";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--eval-every 15: must be a multiple of --checkpoint-every 10"), std::string::npos)
        << e.what();
  }
  o.every = 20;
  o.episodes = 201;
  EXPECT_THROW(ValidateValidationOptions(o, 10, cfg), ConfigError) << "more episodes than validation worlds";
  o.episodes = 50;
  try {
    ValidateValidationOptions(o, 10, cfg);
    FAIL() << "no qs-eval in " << o.bin_dir;
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("qs-eval"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace qs

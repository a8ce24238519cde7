// The validation results qs-train's validator hands to the learner: written whole, found newest
// first above what was reported, temporaries and damaged files never reported.
#include "learner/service/validation_results.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

ValidationResult Result(uint64_t version, float success_256) {
  ValidationResult r;
  r.set_policy_version(version);
  r.set_env_steps(static_cast<int64_t>(version) * 8192);
  r.set_success_256(success_256);
  r.set_mode("sampled");
  return r;
}

TEST(ValidationResultsTest, TheNewestAboveWhatWasReported) {
  const io::TempDir tmp;
  const std::string dir = tmp / "validation";
  EXPECT_FALSE(NewestValidationResult(dir, 0)) << "no folder yet: nothing to report";
  WriteValidationResult(dir, Result(10, 0.25f));
  WriteValidationResult(dir, Result(30, 0.75f));
  WriteValidationResult(dir, Result(20, 0.5f));
  // A temporary left by a crash, a stranger and qs-eval's own folder are never results.
  std::ofstream(dir + "/v000000000040.pb.tmp") << "partial";
  std::ofstream(dir + "/notes.txt") << "x";
  std::filesystem::create_directories(dir + "/v000000000050");
  const auto newest = NewestValidationResult(dir, 0);
  ASSERT_TRUE(newest);
  EXPECT_EQ(newest->policy_version(), 30u);
  EXPECT_FLOAT_EQ(newest->success_256(), 0.75f);
  EXPECT_EQ(newest->env_steps(), 30 * 8192);
  EXPECT_EQ(NewestValidationResult(dir, 20)->policy_version(), 30u);
  EXPECT_FALSE(NewestValidationResult(dir, 30)) << "reported already";
}

TEST(ValidationResultsTest, ADamagedFileIsNotReportedAndStopsNothing) {
  const io::TempDir tmp;
  const std::string dir = tmp / "validation";
  WriteValidationResult(dir, Result(10, 0.25f));
  std::ofstream(dir + "/v000000000020.pb") << "\x0a\x10" "abc";  // a field of 16 bytes cut at 3
  EXPECT_FALSE(NewestValidationResult(dir, 10));
  EXPECT_EQ(NewestValidationResult(dir, 0).has_value(), false) << "the newest is damaged: none reported";
}

TEST(ValidationResultsTest, AnUnwritableFolderIsAnIoErrorNamingIt) {
  const io::TempDir tmp;
  std::ofstream(tmp / "file") << "x";
  try {
    WriteValidationResult(tmp / "file/validation", Result(1, 0));
    FAIL() << "wrote under a file";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("file/validation"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace qs

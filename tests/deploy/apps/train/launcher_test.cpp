// FreshRunId: a second qs-train of the same preset gets a run folder of its own instead of the
// learner's refusal, and never one that is taken.
#include "deploy/apps/train/launcher.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "common/transport/transport_config.h"
#include "learner/checkpoint_store.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

namespace fs = std::filesystem;

TEST(FreshRunIdTest, KeepsAFreeNameAndGivesATakenOneADateTimeSuffix) {
  const io::TempDir tmp;
  const std::string runs = tmp.path() + "/runs";
  EXPECT_EQ(FreshRunId(runs, "single-room"), "single-room");  // no runs folder at all
  // A folder without checkpoints (a run that never finished an update) is still free.
  fs::create_directories(runs + "/single-room/checkpoints");
  std::ofstream(runs + "/single-room/metrics.jsonl") << "";
  EXPECT_EQ(FreshRunId(runs, "single-room"), "single-room");

  // With a checkpoint it is taken: the new name is the old one plus the local date and time.
  std::ofstream(runs + "/single-room/checkpoints/" + CheckpointStore::FileName(4)) << "x";
  const std::string fresh = FreshRunId(runs, "single-room");
  EXPECT_TRUE(std::regex_match(fresh, std::regex("single-room-20[0-9]{6}-[0-9]{6}"))) << fresh;
  EXPECT_NO_THROW(ValidateRunId(fresh));  // a run id every process accepts
  EXPECT_FALSE(fs::exists(runs + "/" + fresh));  // it only names, it creates nothing

  // Two launches in the same second: the second gets "-2" (or a later second's name).
  fs::create_directories(runs + "/" + fresh);
  const std::string again = FreshRunId(runs, "single-room");
  EXPECT_NE(again, fresh);
  EXPECT_FALSE(fs::exists(runs + "/" + again));
  EXPECT_TRUE(std::regex_match(again, std::regex("single-room-20[0-9]{6}-[0-9]{6}(-2)?"))) << again;
}

}  // namespace
}  // namespace qs

// qs-replay stats over real files, damaged ones included, and qs-replay's command line.
#include "learner/replay/replay_stats.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>

#include "common/error.h"
#include "deploy/apps/replay/replay_render.h"
#include "learner/replay/rollout_files.h"
#include "learner/replay/rollout_store.h"
#include "tests/integration/process.h"
#include "tests/learner/replay/fake_rollouts.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

namespace fs = std::filesystem;
using testing::FakeChunk;
using testing::FakeEpisode;
using testing::FilesEndingWith;
using io::TempDir;

using testing::Shell;

// One finished file: config, chunks of actors 0 and 1 at versions 4..6, two episodes.
std::string WriteRun(const fs::path& dir) {
  RunConfig run;
  run.set_run_id("stats-run");
  RolloutStore store({dir.string(), 64 << 20, "learner", run});
  for (uint64_t i = 0; i < 6; ++i) store.AddChunk(FakeChunk(static_cast<uint32_t>(i % 2), 0, i / 2, 4 + i / 2, 2000, 4));
  store.AddEpisode(FakeEpisode(0, 0, 0, 3.0f, true));
  store.AddEpisode(FakeEpisode(1, 0, 0, -1.0f, false));
  store.Finish();
  return FilesEndingWith(dir, ".qsr").at(0);
}

// Offsets of every record's header, from an undamaged read.
std::vector<uint64_t> RecordOffsets(const std::string& path) {
  io::RecordReader r(path);
  std::vector<uint64_t> out;
  for (std::string d; r.Next(&d);) out.push_back(r.record_offset());
  return out;
}

TEST(ReplayStatsTest, CountsChunksStepsVersionsActorsAndEpisodes) {
  const TempDir tmp_dir;
  const std::filesystem::path tmp(tmp_dir.path());
  WriteRun(tmp / "rollouts");
  const RolloutStats st = ComputeRolloutStats(ListRolloutFiles({(tmp / "rollouts").string()}));
  EXPECT_EQ(st.chunks, 6u);
  EXPECT_EQ(st.steps, 24u);
  EXPECT_EQ(st.episodes, 2u);
  EXPECT_EQ(st.policy_versions, (std::set<uint64_t>{4, 5, 6}));
  EXPECT_EQ(st.actors, (std::set<uint32_t>{0, 1}));
  EXPECT_EQ(st.runs, (std::set<std::string>{"stats-run"}));
  EXPECT_DOUBLE_EQ(st.return_sum / st.episodes, 1.0);
  EXPECT_EQ(st.successes, 1u);
  EXPECT_EQ(st.duplicate_chunks, 0u);
  ASSERT_EQ(st.files.size(), 1u);
  EXPECT_FALSE(st.files[0].unfinished);
  EXPECT_TRUE(st.files[0].problems.empty());
  // Episodes by A/E/N: chunk i of an (actor, env) holds episode i / 2, 4 steps each.
  ASSERT_EQ(st.episode_list.size(), 4u);  // actors 0 and 1, episodes 0 and 1
  EXPECT_EQ(st.episode_list[0].actor, 0u);
  EXPECT_EQ(st.episode_list[0].episode, 0u);
  EXPECT_EQ(st.episode_list[0].stored_steps, 8u);
  EXPECT_TRUE(st.episode_list[0].has_summary);
  EXPECT_FALSE(st.episode_list[1].has_summary);
  // The same file twice: every chunk key is a duplicate the second time.
  const auto file = ListRolloutFiles({(tmp / "rollouts").string()}).at(0);
  EXPECT_EQ(ComputeRolloutStats({file, file}).duplicate_chunks, 6u);
}

TEST(ReplayStatsTest, ADamagedFileReportsEachCorruptRecordWithItsOffsetAndReadsTheRest) {
  const TempDir tmp_dir;
  const std::filesystem::path tmp(tmp_dir.path());
  const std::string path = WriteRun(tmp / "rollouts");
  const auto offsets = RecordOffsets(path);  // config, 6 chunks, 2 episodes
  ASSERT_EQ(offsets.size(), 9u);
  const uint64_t size = fs::file_size(path);
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(offsets[2] + io::kRecordHeaderSize + 100));  // chunk 2's data
    f.put('\x5a');
    f.seekp(static_cast<std::streamoff>(offsets[5] + 3));  // chunk 5's length
    f.put('\x7f');
  }
  fs::resize_file(path, size - 5);  // tears the last episode
  const RolloutStats st = ComputeRolloutStats({path});
  ASSERT_EQ(st.files.size(), 1u);
  const auto& p = st.files[0].problems;
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].offset, offsets[2]);
  EXPECT_EQ(p[0].reason, "data checksum mismatch");
  EXPECT_EQ(p[1].offset, offsets[5]);
  EXPECT_EQ(p[1].reason, "header checksum mismatch");
  EXPECT_EQ(p[1].skipped_bytes, offsets[6] - offsets[5]);
  EXPECT_EQ(p[2].offset, offsets[8]);
  EXPECT_EQ(st.chunks, 4u);    // the other four
  EXPECT_EQ(st.episodes, 1u);  // the first one

  std::string out;
  ASSERT_EQ(Shell(std::string(QS_REPLAY_BIN) + " stats --json " + path, &out), 0) << out;
  for (int i : {2, 5, 8}) EXPECT_NE(out.find("\"offset\": " + std::to_string(offsets[i])), std::string::npos) << out;
  EXPECT_NE(out.find("\"chunks\": 4,"), std::string::npos) << out;
  ASSERT_EQ(Shell(std::string(QS_REPLAY_BIN) + " stats " + path, &out), 0) << out;
  EXPECT_NE(out.find("corrupt records  3"), std::string::npos) << out;
  EXPECT_NE(out.find(path + " at offset " + std::to_string(offsets[2]) + ": data checksum mismatch"), std::string::npos) << out;
}

TEST(ReplayStatsTest, AnUnfinishedFileIsReadAndReportedAsUnfinished) {
  const TempDir tmp_dir;
  const std::filesystem::path tmp(tmp_dir.path());
  const std::string path = WriteRun(tmp / "rollouts");
  fs::rename(path, path + ".tmp");
  std::string out;
  ASSERT_EQ(Shell(std::string(QS_REPLAY_BIN) + " stats --json " + (tmp / "rollouts").string(), &out), 0) << out;
  EXPECT_NE(out.find("\"unfinished_files\": [\"" + path + ".tmp\"]"), std::string::npos) << out;
  EXPECT_NE(out.find("\"chunks\": 6,"), std::string::npos) << out;
}

TEST(ReplayStatsTest, BadCommandLinesAreOneLineErrorsNamingTheProblem) {
  const TempDir tmp_dir;
  const std::filesystem::path tmp(tmp_dir.path());
  const std::string bin = QS_REPLAY_BIN;
  struct Case {
    std::string args, expect;
  } cases[] = {
      {"", "give a command"},
      {"frobnicate", "'frobnicate': unknown command"},
      {"stats", "give one or more rollout files or folders"},
      {"stats " + (tmp / "missing").string(), "missing: no such file or folder"},
      {"stats " + tmp.string(), "no rollout files"},
      {"stats --bogus x", "--bogus: unknown flag"},
      {"publish " + tmp.string(), "--run: required"},
      {"publish x --run 'a b'", "--run"},
      {"render x --episode 1/2 --out v.mp4", "--episode = '1/2': expected ACTOR/ENV/EPISODE"},
      {"render x --episode 0/0/0", "--out: required"},
      {"record", "--run: required"},
      {"record --run r --rotate-mb 0", "--rotate-mb = 0 is out of range"},
  };
  for (const auto& c : cases) {
    std::string out;
    EXPECT_EQ(Shell(bin + " " + c.args, &out), 1) << c.args << ": " << out;
    EXPECT_EQ(out.rfind("qs-replay: ", 0), 0u) << c.args << ": " << out;
    EXPECT_NE(out.find(c.expect), std::string::npos) << c.args << ": " << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << c.args << ": " << out;
  }
  std::string out;
  for (const char* cmd : {"--help", "stats --help", "publish --help", "record --help", "render --help"}) {
    EXPECT_EQ(Shell(bin + " " + cmd, &out), 0) << cmd << ": " << out;
    EXPECT_NE(out.find("--"), std::string::npos) << cmd;
  }
}

TEST(ReplayStatsTest, EpisodeIdsParse) {
  const EpisodeRef e = ParseEpisodeRef("3/1/42");
  EXPECT_EQ(e.actor, 3u);
  EXPECT_EQ(e.env, 1u);
  EXPECT_EQ(e.episode, 42u);
  for (const char* bad : {"", "1/2", "1/2/3/4", "a/b/c", "1/2/3x", "-1/0/0", "4294967296/0/0"})
    EXPECT_THROW(ParseEpisodeRef(bad), ConfigError) << bad;
}

}  // namespace
}  // namespace qs

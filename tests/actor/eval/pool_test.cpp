// qs-eval pool: training seeds' evaluations of the same worlds read as one method; what it
// refuses (no folder, a folder twice, other worlds, scenario or budget), each with a
// message naming the folder and no result folder left behind.
#include <gtest/gtest.h>

#include <filesystem>

#include "actor/eval/compare.h"
#include "actor/eval/eval_command.h"
#include "actor/eval/results_io.h"
#include "common/error.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {
namespace fs = std::filesystem;

EpisodeRecord Episode(uint64_t seed, int budget, int success_step, int invalid) {
  EpisodeRecord r;
  r.seed = seed;
  r.success_step = success_step;
  r.invalid_actions = invalid;
  r.ret = r.ret_full = 0.5 * seed;
  for (int t = 0; t <= budget; ++t)
    r.h_mu.push_back(success_step >= 0 && t >= success_step ? 0.01f : static_cast<float>(1.0 - 0.5 * t / budget));
  return r;
}

class Pooling : public ::testing::Test {
 protected:
  // An evaluation folder as qs-eval writes it: summary.json and episodes.csv.
  std::string Folder(const std::string& method, const std::string& scenario, std::vector<EpisodeRecord> rs) {
    const std::string dir = (root_ / (method + "-" + scenario)).string();
    fs::create_directories(dir);
    WriteEpisodesCsv(dir + "/episodes.csv", rs);
    WriteSummaryJson(dir + "/summary.json", Summarize(method, scenario, 0.05, rs));
    return dir;
  }
  std::string Seed(const std::string& method, int success_every, int budget = 8, uint64_t first = 1) {
    std::vector<EpisodeRecord> rs;
    for (uint64_t s = first; s < first + 6; ++s)
      rs.push_back(Episode(s, budget, s % success_every == 0 ? -1 : static_cast<int>(s % budget) + 1, static_cast<int>(s)));
    return Folder(method, "multi-room", rs);
  }
  void ExpectRefused(PoolOptions o, const std::string& needle) {
    o.out = out_.string();
    try {
      Pool(o);
      ADD_FAILURE() << "pooled, expected an error naming " << needle;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(out_ / "full-multi-room"));
  }

  const io::TempDir tmp_;
  const fs::path root_{tmp_.path()}, out_{root_ / "pooled"};
};

TEST_F(Pooling, TheEpisodesOfEveryFolderOneAfterTheOtherAndTheirSummary) {
  const std::string s1 = Seed("full-s1", 2), s2 = Seed("full-s2", 3);
  // One folder is a row of one seed so far: its episodes under the new name.
  const EvaluateResult one = Pool({{s1}, "one", out_.string()});
  EXPECT_EQ(ReadEpisodesCsv(one.dir + "/episodes.csv").size(), 6u);
  EXPECT_EQ(LoadMethodResult(one.dir).id.method, "one");
  PoolOptions o;
  o.dirs = {s1, s2};
  o.name = "full";
  o.out = out_.string();
  const EvaluateResult r = Pool(o);
  EXPECT_EQ(r.dir, (out_ / "full-multi-room").string());

  std::vector<EpisodeRecord> both = ReadEpisodesCsv(s1 + "/episodes.csv");
  for (const auto& e : ReadEpisodesCsv(s2 + "/episodes.csv")) both.push_back(e);
  const EvalSummary want = Summarize("full", "multi-room", 0.05, both);
  EXPECT_EQ(r.summary.episodes, 12);
  EXPECT_EQ(r.summary.successes, want.successes);
  EXPECT_DOUBLE_EQ(r.summary.success_mid, want.success_mid);
  EXPECT_DOUBLE_EQ(r.summary.steps_to_success.mean, want.steps_to_success.mean);
  EXPECT_DOUBLE_EQ(r.summary.invalid_actions.mean, 3.5);

  // The folder reads back as any evaluation: its episodes in order, the name, where it came from.
  const MethodResult back = LoadMethodResult(r.dir);
  EXPECT_EQ(back.id.method, "full");
  EXPECT_EQ(back.id.scenario, "multi-room");
  ASSERT_EQ(back.records.size(), 12u);
  EXPECT_EQ(back.records[0].seed, 1u);
  EXPECT_EQ(back.records[6].seed, 1u);
  EXPECT_EQ(back.records[6].success_step, both[6].success_step);
  const std::string json = ReadTextFile(r.dir + "/summary.json");
  EXPECT_NE(json.find("\"pooled_from\": [\"full-s1\", \"full-s2\"]"), std::string::npos) << json;
  for (const char* f : {"curves.csv", "table.md"}) EXPECT_TRUE(fs::exists(fs::path(r.dir) / f)) << f;

  // compare tests the pooled method against another pooled one.
  PoolOptions a = o;
  a.dirs = {Seed("ablation-s1", 1), Seed("ablation-s2", 1)};  // never succeeds
  a.name = "ablation";
  const EvaluateResult ra = Pool(a);
  const std::vector<TestRow> rows = CompareMethods({LoadMethodResult(r.dir), LoadMethodResult(ra.dir)});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].method, "ablation");
  EXPECT_LT(rows[0].success_p, 1e-3);
}

TEST_F(Pooling, RefusesWhatIsNotOneMethodOnTheSameWorlds) {
  const std::string s1 = Seed("full-s1", 2);
  ExpectRefused({{}, "full", ""}, "give the evaluation folders");
  ExpectRefused({{s1, Seed("full-s2", 3)}, "", ""}, "--name");
  ExpectRefused({{s1, (root_ / "full-s1-multi-room" / ".").string()}, "full", ""}, "given twice");
  ExpectRefused({{s1, Seed("other-worlds", 3, 8, 7)}, "full", ""}, "other-worlds-multi-room ran other world seeds");
  ExpectRefused({{s1, Seed("longer", 3, 16)}, "full", ""}, "another budget");
  std::vector<EpisodeRecord> rs;
  for (uint64_t s = 1; s <= 6; ++s) rs.push_back(Episode(s, 8, 2, 0));
  ExpectRefused({{s1, Folder("single", "single-room", rs)}, "full", ""}, "of scenario single-room");
  // A folder that is no evaluation: IoError naming its summary.
  fs::create_directories(root_ / "empty");
  PoolOptions o{{s1, (root_ / "empty").string()}, "full", out_.string()};
  EXPECT_THROW(Pool(o), IoError);
  // One that does not exist: an IoError naming it too (not a filesystem error from the
  // given-twice check).
  o.dirs = {s1, (root_ / "nowhere").string()};
  try {
    Pool(o);
    ADD_FAILURE() << "a missing folder was pooled";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out_ / "full-multi-room"));
}

}  // namespace
}  // namespace qs

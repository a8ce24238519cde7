// Result files and tables: statistics of a summary, CSV and JSON round trips, malformed files,
// the Table 5.1 markdown layout, the staged output folder, and the comparison's tests.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "actor/eval/compare.h"
#include "actor/eval/episode_record.h"
#include "actor/eval/results_io.h"
#include "common/error.h"
#include "common/stats.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {
namespace fs = std::filesystem;

EpisodeRecord Record(uint64_t seed, int budget, double h_end, int success_step, int invalid) {
  EpisodeRecord r;
  r.seed = seed;
  r.success_step = success_step;
  r.invalid_actions = invalid;
  r.ret = 1.5 * seed;
  r.ret_full = 1.25 * seed;
  for (int t = 0; t <= budget; ++t) r.h_mu.push_back(static_cast<float>(1.0 - (1.0 - h_end) * t / budget));
  return r;
}

TEST(Statistics, MeanStdAndPercentileLikeNumpy) {
  const MeanStd m = ComputeMeanStd({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_DOUBLE_EQ(m.std, std::sqrt(1.25));  // ddof = 0
  EXPECT_EQ(m.n, 4);
  EXPECT_TRUE(std::isnan(ComputeMeanStd({}).mean));
  // numpy.percentile([4, 1, 3, 2], 5) = 1.15, 95 -> 3.85, 50 -> 2.5
  EXPECT_NEAR(Percentile({4, 1, 3, 2}, 5), 1.15, 1e-12);
  EXPECT_NEAR(Percentile({4, 1, 3, 2}, 95), 3.85, 1e-12);
  EXPECT_NEAR(Percentile({4, 1, 3, 2}, 50), 2.5, 1e-12);
  EXPECT_EQ(Percentile({7}, 95), 7);
}

TEST(Summary, FollowsTable51Definitions) {
  // Budget 8, mid 4. Successes at steps 3 and 6; one failure.
  std::vector<EpisodeRecord> rs = {Record(1, 8, 0.01, 3, 0), Record(2, 8, 0.02, 6, 2), Record(3, 8, 0.5, -1, 4)};
  const EvalSummary s = Summarize("m", "sc", 0.05, rs);
  EXPECT_EQ(s.budget, 8);
  EXPECT_EQ(s.mid, 4);
  EXPECT_NEAR(s.success_mid, 1.0 / 3, 1e-12);
  EXPECT_NEAR(s.success_end, 2.0 / 3, 1e-12);
  EXPECT_DOUBLE_EQ(s.steps_to_success.mean, 4.5);  // successful episodes only
  EXPECT_DOUBLE_EQ(s.steps_to_success.std, 1.5);
  EXPECT_NEAR(s.residual_entropy.mean, (0.01 + 0.02 + 0.5) / 3, 1e-6);
  EXPECT_DOUBLE_EQ(s.invalid_actions.mean, 2.0);
  ASSERT_EQ(s.success_rate.size(), 9u);
  EXPECT_EQ(s.success_rate[2], 0.0);
  EXPECT_NEAR(s.success_rate[3], 1.0 / 3, 1e-12);
  EXPECT_NEAR(s.success_rate[8], 2.0 / 3, 1e-12);
  EXPECT_NEAR(s.mean_h[0], 1.0, 1e-6);
  EXPECT_LE(s.p5_h[8], s.mean_h[8]);
  EXPECT_GE(s.p95_h[8], s.mean_h[8]);
  rs.push_back(Record(4, 6, 0.1, -1, 0));
  EXPECT_THROW(Summarize("m", "sc", 0.05, rs), std::invalid_argument);  // mixed budgets
}

TEST(EpisodesCsv, RoundTripsExactly) {
  const io::TempDir tmp;
  const std::string dir = tmp.path();
  const std::vector<EpisodeRecord> rs = {Record(1, 16, 0.03, 12, 1), Record(2, 16, 0.4, -1, 0)};
  WriteEpisodesCsv(dir + "/episodes.csv", rs);
  std::ifstream in(dir + "/episodes.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("seed,success,success_step,h_mu_t8,h_mu_t16,invalid_actions,return,return_full,h_0,h_1,", 0), 0u);
  const std::vector<EpisodeRecord> back = ReadEpisodesCsv(dir + "/episodes.csv");
  ASSERT_EQ(back.size(), rs.size());
  for (size_t i = 0; i < rs.size(); ++i) {
    EXPECT_EQ(back[i].seed, rs[i].seed);
    EXPECT_EQ(back[i].success_step, rs[i].success_step);
    EXPECT_EQ(back[i].invalid_actions, rs[i].invalid_actions);
    EXPECT_EQ(back[i].ret, rs[i].ret);
    EXPECT_EQ(back[i].ret_full, rs[i].ret_full);
    EXPECT_EQ(back[i].h_mu, rs[i].h_mu);  // %.9g round-trips floats
  }
}

TEST(EpisodesCsv, RejectsTruncatedAndForeignFiles) {
  const io::TempDir tmp;
  const std::string dir = tmp.path();
  WriteEpisodesCsv(dir + "/ok.csv", {Record(1, 8, 0.03, 5, 0), Record(2, 8, 0.03, 5, 0)});
  std::string text = ReadTextFile(dir + "/ok.csv");
  WriteTextFile(dir + "/truncated.csv", text.substr(0, text.size() - 20));
  EXPECT_THROW(ReadEpisodesCsv(dir + "/truncated.csv"), IoError);
  WriteTextFile(dir + "/foreign.csv", "a,b,c\n1,2,3\n");
  try {
    ReadEpisodesCsv(dir + "/foreign.csv");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("foreign.csv"), std::string::npos);
  }
  EXPECT_THROW(ReadEpisodesCsv(dir + "/missing.csv"), IoError);
  WriteTextFile(dir + "/headeronly.csv", text.substr(0, text.find('\n') + 1));
  EXPECT_THROW(ReadEpisodesCsv(dir + "/headeronly.csv"), IoError);
}

// Shipped policy folders keep episodes.csv gzipped (gzip -9): read the same records back, and a
// cut or foreign .gz is an error naming the file.
TEST(EpisodesCsv, ReadsGzippedRecordsAndRejectsDamagedOnes) {
  const io::TempDir tmp;
  const std::string dir = tmp.path();
  WriteEpisodesCsv(dir + "/episodes.csv", {Record(1, 16, 0.03, 12, 1), Record(2, 16, 0.4, -1, 0)});
  const std::string text = ReadTextFile(dir + "/episodes.csv");
  const auto write_gz = [&](const std::string& path, const std::string& bytes) {
    gzFile gz = gzopen(path.c_str(), "wb9");
    ASSERT_NE(gz, nullptr);
    ASSERT_EQ(gzwrite(gz, bytes.data(), static_cast<unsigned>(bytes.size())), static_cast<int>(bytes.size()));
    ASSERT_EQ(gzclose(gz), Z_OK);
  };
  write_gz(dir + "/episodes.csv.gz", text);
  EXPECT_EQ(EpisodesCsvIn(dir), dir + "/episodes.csv");  // the plain file first
  const std::vector<EpisodeRecord> plain = ReadEpisodesCsv(dir + "/episodes.csv");
  fs::remove(dir + "/episodes.csv");
  ASSERT_EQ(EpisodesCsvIn(dir), dir + "/episodes.csv.gz");
  const std::vector<EpisodeRecord> back = ReadEpisodesCsv(EpisodesCsvIn(dir));
  ASSERT_EQ(back.size(), plain.size());
  for (size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].seed, plain[i].seed);
    EXPECT_EQ(back[i].success_step, plain[i].success_step);
    EXPECT_EQ(back[i].h_mu, plain[i].h_mu);
  }
  const auto error_of = [](const std::string& path) {
    try {
      ReadEpisodesCsv(path);
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string gz = ReadTextFile(dir + "/episodes.csv.gz");
  WriteTextFile(dir + "/cut.csv.gz", gz.substr(0, gz.size() / 2));
  EXPECT_NE(error_of(dir + "/cut.csv.gz").find(dir + "/cut.csv.gz: damaged or truncated gzip stream"), std::string::npos)
      << error_of(dir + "/cut.csv.gz");
  WriteTextFile(dir + "/plain.csv.gz", text);
  EXPECT_EQ(error_of(dir + "/plain.csv.gz"), dir + "/plain.csv.gz: not a gzip file");
  fs::remove(dir + "/episodes.csv.gz");
  EXPECT_EQ(error_of(dir + "/episodes.csv.gz"), "cannot read " + dir + "/episodes.csv.gz");
  try {
    EpisodesCsvIn(dir);
    FAIL() << "a folder without episodes was accepted";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot read " + dir + "/episodes.csv (nor " + dir + "/episodes.csv.gz)");
  }
}

TEST(SummaryJson, IdentityReadsBack) {
  const io::TempDir tmp;
  const std::string dir = tmp.path();
  const EvalSummary s = Summarize("greedy \"x\"", "multi-room", 0.05, {Record(1, 8, 0.03, 5, 0)});
  WriteSummaryJson(dir + "/summary.json", s, "  \"threads\": 2");
  const SummaryIdentity id = ReadSummaryIdentity(dir + "/summary.json");
  EXPECT_EQ(id.method, "greedy \"x\"");
  EXPECT_EQ(id.scenario, "multi-room");
  EXPECT_NEAR(id.beta, 0.05, 1e-12);
  const std::string text = ReadTextFile(dir + "/summary.json");
  EXPECT_NE(text.find("\"steps_to_success\": {\"mean\": 5, \"std\": 0, \"n\": 1}"), std::string::npos) << text;
  WriteTextFile(dir + "/bad.json", "{\"method\": ");
  EXPECT_THROW(ReadSummaryIdentity(dir + "/bad.json"), IoError);
}

TEST(Table, HasTheLayoutOfTable51) {
  EvalSummary a = Summarize("greedy", "multi-room", 0.05, {Record(1, 512, 0.04, 300, 1), Record(2, 512, 0.3, -1, 3)});
  EvalSummary b = Summarize("random", "multi-room", 0.05, {Record(1, 512, 0.7, -1, 10), Record(2, 512, 0.8, -1, 20)});
  const std::string md = FormatTable({a, b});
  EXPECT_EQ(md,
            "| Scenario | Method | Success t=256 | Success t=512 | Steps to success | Residual entropy | Invalid actions |\n"
            "|---|---|---:|---:|---:|---:|---:|\n"
            "| multi-room | greedy | 0.00 | 0.50 | 300.0 ± 0.0 | 0.1700 ± 0.1300 | 2.0 ± 1.0 |\n"
            "|  | random | 0.00 | 0.00 | — | 0.7500 ± 0.0500 | 15.0 ± 5.0 |\n");
}

TEST(StagedDir, AppearsOnlyWhenCommitted) {
  const io::TempDir tmp;
  const std::string dir = tmp.path();
  {
    StagedDir d(dir + "/out/a");
    WriteTextFile(d.path() + "/f.txt", "x");
    EXPECT_FALSE(fs::exists(dir + "/out/a"));
  }  // not committed: nothing left
  EXPECT_FALSE(fs::exists(dir + "/out/a"));
  EXPECT_TRUE(fs::is_empty(dir + "/out"));
  {
    StagedDir d(dir + "/out/a");
    WriteTextFile(d.path() + "/f.txt", "1");
    d.Commit();
  }
  EXPECT_EQ(ReadTextFile(dir + "/out/a/f.txt"), "1");
  {
    StagedDir d(dir + "/out/a/");  // replaces the old folder; trailing slash allowed
    WriteTextFile(d.path() + "/g.txt", "2");
    d.Commit();
  }
  EXPECT_FALSE(fs::exists(dir + "/out/a/f.txt"));
  EXPECT_EQ(ReadTextFile(dir + "/out/a/g.txt"), "2");
  // A file where a folder should be: a one-line IoError, nothing created.
  WriteTextFile(dir + "/file", "");
  EXPECT_THROW(StagedDir(dir + "/file/sub/x"), IoError);
}

MethodResult Method(const std::string& name, std::vector<EpisodeRecord> rs) {
  MethodResult m;
  m.id = {name, "multi-room", 0.05};
  m.records = std::move(rs);
  m.summary = Summarize(name, "multi-room", 0.05, m.records);
  return m;
}

TEST(Compare, TestsEveryMethodAgainstTheFirstOneSided) {
  std::vector<EpisodeRecord> good, bad;
  for (int i = 0; i < 20; ++i) {
    good.push_back(Record(i + 1, 64, 0.01 + 0.001 * i, i < 19 ? 20 + i : -1, i % 2));
    bad.push_back(Record(i + 1, 64, 0.2 + 0.01 * i, i < 5 ? 50 + i : -1, 3 + i % 4));
  }
  const std::vector<MethodResult> results = {Method("ours", good), Method("greedy", bad)};
  const std::vector<TestRow> rows = CompareMethods(results);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].reference, "ours");
  EXPECT_EQ(rows[0].method, "greedy");
  EXPECT_TRUE(rows[0].same_seeds);
  // Binomial: 5 of 20 against the reference's 19/20, alternative "less".
  EXPECT_DOUBLE_EQ(rows[0].success_p, stats::BinomialTest(5, 20, 0.95, stats::Alternative::kLess));
  EXPECT_LT(rows[0].residual_p, 1e-6);  // every "bad" residual is above every "good" one
  EXPECT_LT(rows[0].steps_p, 1e-3);
  EXPECT_LT(rows[0].invalid_p, 1e-4);
  // Reversed roles: the other method is better, so the one-sided p-values are large.
  const std::vector<TestRow> rev = CompareMethods({Method("greedy", bad), Method("ours", good)});
  EXPECT_GT(rev[0].residual_p, 0.99);
  const std::string md = FormatComparison(results, rows);
  EXPECT_NE(md.find("| multi-room | ours | greedy |"), std::string::npos) << md;
}

}  // namespace
}  // namespace qs

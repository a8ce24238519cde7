// Statistics against SciPy 1.10.1 (values printed by tests/common/stats_fixtures.py, which
// defines the same samples by the same formulas) and against cases worked by hand.
#include "common/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace qs::stats {
namespace {

std::vector<double> TiedA(int n) { std::vector<double> v; for (int i = 0; i < n; ++i) v.push_back(((i * 7919) % 1000) / 50); return v; }
std::vector<double> TiedB(int n) { std::vector<double> v; for (int i = 0; i < n; ++i) v.push_back(((i * 104729 + 13) % 1000) / 45); return v; }
std::vector<double> ZerosA(int n) { std::vector<double> v; for (int i = 0; i < n; ++i) v.push_back(std::max(0, (i * 37) % 23 - 17)); return v; }
std::vector<double> ZerosB(int n) { std::vector<double> v; for (int i = 0; i < n; ++i) v.push_back(std::max(0, (i * 53) % 19 - 12)); return v; }
std::vector<double> ContA(int n) { std::vector<double> v; for (int i = 0; i < n; ++i) v.push_back(0.3 + 0.2 * std::sin(1.3 * i + 0.1)); return v; }
std::vector<double> ContB(int n) { std::vector<double> v; for (int i = 0; i < n; ++i) v.push_back(0.35 + 0.25 * std::sin(0.7 * i + 2.0)); return v; }

Alternative Parse(const std::string& s) {
  if (s == "less") return Alternative::kLess;
  if (s == "greater") return Alternative::kGreater;
  return Alternative::kTwoSided;
}

struct MwuCase {
  const char* sample;
  const char* alternative;
  bool continuity;
  double u, p;
};
// scipy.stats.mannwhitneyu(x, y, alternative=..., method="asymptotic", use_continuity=...)
const MwuCase kMwu[] = {
    {"tied", "greater", true, 17922.0, 0.9640510200751148},
    {"tied", "greater", false, 17922.0, 0.9640168109170991},
    {"tied", "less", true, 17922.0, 0.0360174249007856},
    {"tied", "less", false, 17922.0, 0.035983189082900865},
    {"tied", "two-sided", true, 17922.0, 0.0720348498015712},
    {"tied", "two-sided", false, 17922.0, 0.07196637816580173},
    {"zeros", "greater", true, 17772.5, 0.9934851400401673},
    {"zeros", "greater", false, 17772.5, 0.9934749422434931},
    {"zeros", "less", true, 17772.5, 0.0065352696688711605},
    {"zeros", "less", false, 17772.5, 0.006525057756506945},
    {"zeros", "two-sided", true, 17772.5, 0.013070539337742321},
    {"zeros", "two-sided", false, 17772.5, 0.01305011551301389},
    {"cont", "greater", true, 4699.0, 0.9823158868109011},
    {"cont", "greater", false, 4699.0, 0.9822718779387695},
    {"cont", "less", true, 4699.0, 0.01777222434693103},
    {"cont", "less", false, 4699.0, 0.01772812206123055},
    {"cont", "two-sided", true, 4699.0, 0.03554444869386206},
    {"cont", "two-sided", false, 4699.0, 0.0354562441224611},
    {"small", "greater", true, 0.0, 0.9854518341293739},
    {"small", "greater", false, 0.0, 0.9752326932821866},
    {"small", "less", true, 0.0, 0.04042779918502612},
    {"small", "less", false, 0.0, 0.024767306717813353},
    {"small", "two-sided", true, 0.0, 0.08085559837005224},
    {"small", "two-sided", false, 0.0, 0.049534613435626706},
};

TEST(MannWhitneyU, MatchesScipyAsymptotic) {
  for (const MwuCase& c : kMwu) {
    const std::string s = c.sample;
    std::vector<double> x, y;
    if (s == "tied") x = TiedA(200), y = TiedB(200);
    if (s == "zeros") x = ZerosA(200), y = ZerosB(200);
    if (s == "cont") x = ContA(58), y = ContB(198);
    if (s == "small") x = {1, 2, 3}, y = {4, 5, 6};
    const MannWhitneyResult r = MannWhitneyU(x, y, Parse(c.alternative), c.continuity);
    SCOPED_TRACE(s + " " + c.alternative + (c.continuity ? " continuity" : ""));
    EXPECT_DOUBLE_EQ(r.u, c.u);
    EXPECT_NEAR(r.p, c.p, 1e-12 + 1e-9 * c.p);
  }
}

TEST(MannWhitneyU, HandWorkedCase) {
  // x = {1, 2, 3}, y = {4, 5, 6}: R1 = 6, U1 = 6 - 6 = 0, mu = 4.5, sigma^2 = 9 * 7 / 12 = 5.25.
  // "less" uses U2 = 9: z = (9 - 4.5 - 0.5) / sqrt(5.25).
  const MannWhitneyResult r = MannWhitneyU({1, 2, 3}, {4, 5, 6}, Alternative::kLess, true);
  EXPECT_DOUBLE_EQ(r.u, 0.0);
  EXPECT_NEAR(r.z, 4.0 / std::sqrt(5.25), 1e-12);
  EXPECT_NEAR(r.p, 0.5 * std::erfc(4.0 / std::sqrt(5.25) / std::sqrt(2.0)), 1e-15);
  // Without continuity correction, appendix C's formula: z = (U - mu) / sigma.
  const MannWhitneyResult plain = MannWhitneyU({1, 2, 3}, {4, 5, 6}, Alternative::kGreater, false);
  EXPECT_NEAR(plain.z, -4.5 / std::sqrt(5.25), 1e-12);
}

TEST(MannWhitneyU, TiesAverageRanksAndShrinkTheVariance) {
  // Pooled {0, 0, 0, 1 | 0, 1, 1, 1}: zeros share rank 2.5, ones rank 6.5.
  // R1 = 3 * 2.5 + 6.5 = 14, U1 = 14 - 10 = 4; ties: 2 groups of 4, sum t^3 - t = 120.
  // sigma^2 = 16 / 12 * (9 - 120 / 56).
  const MannWhitneyResult r = MannWhitneyU({0, 0, 0, 1}, {0, 1, 1, 1}, Alternative::kLess, false);
  EXPECT_DOUBLE_EQ(r.u, 4.0);
  EXPECT_NEAR(r.z, (12.0 - 8.0) / std::sqrt(16.0 / 12.0 * (9.0 - 120.0 / 56.0)), 1e-12);
}

TEST(MannWhitneyU, AllTiedGivesOne) {
  EXPECT_EQ(MannWhitneyU({0, 0, 0}, {0, 0}, Alternative::kGreater).p, 1.0);
  EXPECT_EQ(MannWhitneyU({0, 0, 0}, {0, 0}, Alternative::kTwoSided).p, 1.0);
}

TEST(MannWhitneyU, DirectionOfTheOneSidedTest) {
  // x clearly larger: "greater" tiny, "less" near 1.
  std::vector<double> x, y;
  for (int i = 0; i < 50; ++i) x.push_back(100 + i), y.push_back(i);
  EXPECT_LT(MannWhitneyU(x, y, Alternative::kGreater).p, 1e-10);
  EXPECT_GT(MannWhitneyU(x, y, Alternative::kLess).p, 0.999);
}

TEST(MannWhitneyU, RejectsEmptyAndNaN) {
  EXPECT_THROW(MannWhitneyU({}, {1.0}, Alternative::kLess), std::invalid_argument);
  EXPECT_THROW(MannWhitneyU({1.0}, {std::nan("")}, Alternative::kLess), std::invalid_argument);
}

struct BinomCase {
  int k, n;
  double p;
  const char* alternative;
  double pvalue;
};
// scipy.stats.binomtest(k, n, p, alternative=...).pvalue
const BinomCase kBinom[] = {
    {194, 200, 0.97, "less", 0.5567707876715928},
    {194, 200, 0.97, "greater", 0.6063152009915012},
    {194, 200, 0.97, "two-sided", 1.0},
    {166, 200, 0.97, "less", 3.689802729736018e-16},
    {166, 200, 0.97, "greater", 1.0},
    {166, 200, 0.97, "two-sided", 3.689802729736018e-16},
    {3, 10, 0.5, "less", 0.171875},
    {3, 10, 0.5, "greater", 0.9453125},
    {3, 10, 0.5, "two-sided", 0.34375},
    {7, 20, 0.2, "less", 0.9678573369191248},
    {7, 20, 0.2, "greater", 0.08669251356740035},
    {7, 20, 0.2, "two-sided", 0.09822172861346881},
    {58, 200, 0.99, "less", 6.977882277792035e-234},
    {58, 200, 0.99, "greater", 1.0},
    {58, 200, 0.99, "two-sided", 6.977882277792035e-234},
    {0, 200, 0.29, "less", 1.7851295693460996e-30},
    {0, 200, 0.29, "greater", 1.0},
    {0, 200, 0.29, "two-sided", 2.710839193925662e-30},
    {200, 200, 0.5, "less", 1.0},
    {200, 200, 0.5, "greater", 6.223015277861142e-61},
    {200, 200, 0.5, "two-sided", 1.2446030555722283e-60},
    {1, 2, 0.5, "less", 0.75},
    {1, 2, 0.5, "greater", 0.75},
    {1, 2, 0.5, "two-sided", 1.0},
    {32, 200, 0.97, "less", 6.454863018546551e-220},
    {32, 200, 0.97, "greater", 1.0},
    {32, 200, 0.97, "two-sided", 6.454863018546551e-220},
};

TEST(BinomialTest, MatchesScipy) {
  for (const BinomCase& c : kBinom) {
    SCOPED_TRACE(std::to_string(c.k) + "/" + std::to_string(c.n) + " p=" + std::to_string(c.p) + " " + c.alternative);
    EXPECT_NEAR(BinomialTest(c.k, c.n, c.p, Parse(c.alternative)), c.pvalue, 1e-12 + 1e-9 * c.pvalue);
  }
}

TEST(BinomialTest, HandWorkedCases) {
  // 3 of 10 at p = 0.5: P(X <= 3) = (1 + 10 + 45 + 120) / 1024.
  EXPECT_NEAR(BinomialTest(3, 10, 0.5, Alternative::kLess), 176.0 / 1024.0, 1e-14);
  EXPECT_NEAR(BinomialPmf(2, 4, 0.5), 6.0 / 16.0, 1e-15);
  // Degenerate null probabilities.
  EXPECT_EQ(BinomialTest(0, 5, 0.0, Alternative::kTwoSided), 1.0);
  EXPECT_EQ(BinomialTest(1, 5, 0.0, Alternative::kGreater), 0.0);
  EXPECT_EQ(BinomialTest(5, 5, 1.0, Alternative::kLess), 1.0);
}

TEST(BinomialTest, RejectsBadArguments) {
  EXPECT_THROW(BinomialTest(1, 0, 0.5, Alternative::kLess), std::invalid_argument);
  EXPECT_THROW(BinomialTest(6, 5, 0.5, Alternative::kLess), std::invalid_argument);
  EXPECT_THROW(BinomialTest(1, 5, 1.5, Alternative::kLess), std::invalid_argument);
}

TEST(Normal, MatchesScipy) {
  const double kCases[][3] = {
      {0.0, 0.5, 0.5},
      {1.0, 0.8413447460685429, 0.15865525393145707},
      {1.959963984540054, 0.975, 0.025},
      {-3.0, 0.0013498980316300933, 0.9986501019683699},
      {-8.0, 6.22096057427174e-16, 0.9999999999999993},
      {8.0, 0.9999999999999993, 6.22096057427174e-16},
      {37.0, 1.0, 5.7255712225239266e-300},
  };
  for (const auto& c : kCases) {
    EXPECT_NEAR(NormalCdf(c[0]), c[1], 1e-15 + 1e-12 * c[1]) << c[0];
    EXPECT_NEAR(NormalSf(c[0]), c[2], 1e-12 * c[2] + 1e-300) << c[0];
  }
}

}  // namespace
}  // namespace qs::stats

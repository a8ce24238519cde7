// qs-eval compare: several evaluations side by side with the significance tests of §5.1 and
// appendix C (Tables 5.3 and 5.5 layout).
//
// Within each scenario the first folder given is the reference ("our method" in the thesis's
// wording) and every other method is tested against it, one-sided, with the alternative that the
// other method is worse:
//   success rate      exact binomial test, k = the other method's successes in its n episodes,
//                     null probability p0 = the reference's observed success rate, alternative
//                     "less" (scipy.stats.binomtest(k, n, p0, alternative="less")). This is
//                     appendix C's one-sample test with the reference's rate as the hypothesised
//                     value; it reproduces Table 5.3's local-map row (194/200 vs 0.97: p = 0.557).
//   steps to success  Mann–Whitney U (normal approximation, tie + continuity correction),
//   residual entropy  other vs reference, alternative "greater": the other method's values are
//   invalid actions   stochastically higher. Steps to success use successful episodes only.
#pragma once

#include <string>
#include <vector>

#include "actor/eval/episode_record.h"
#include "actor/eval/results_io.h"

namespace qs {

struct MethodResult {
  std::string dir;
  SummaryIdentity id;
  std::vector<EpisodeRecord> records;
  EvalSummary summary;
};

// Reads dir/summary.json and dir/episodes.csv (or .csv.gz: EpisodesCsvIn); IoError naming the file on any problem.
MethodResult LoadMethodResult(const std::string& dir);

struct TestRow {
  std::string scenario, reference, method;
  double success_p = 1.0;  // binomial test
  double steps_p = 1.0, residual_p = 1.0, invalid_p = 1.0;  // Mann–Whitney U; NaN when a side has no values
  bool same_seeds = true;  // both ran the same worlds (the thesis's fair comparison)
};

// Tests for every non-reference method of every scenario, in input order.
std::vector<TestRow> CompareMethods(const std::vector<MethodResult>& results);

// Markdown: the Table 5.1 layout for all results, then the tests table.
std::string FormatComparison(const std::vector<MethodResult>& results, const std::vector<TestRow>& tests);

}  // namespace qs

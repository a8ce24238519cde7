#include "actor/eval/compare.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "common/error.h"
#include "common/stats.h"

namespace qs {
namespace {

double Mwu(const std::vector<double>& other, const std::vector<double>& ref) {
  if (other.empty() || ref.empty()) return std::numeric_limits<double>::quiet_NaN();
  return stats::MannWhitneyU(other, ref, stats::Alternative::kGreater).p;
}

std::vector<double> Steps(const std::vector<EpisodeRecord>& rs) {
  std::vector<double> v;
  for (const auto& r : rs)
    if (r.success()) v.push_back(r.success_step);
  return v;
}
std::vector<double> Residual(const std::vector<EpisodeRecord>& rs) {
  std::vector<double> v;
  for (const auto& r : rs) v.push_back(r.h_mu.back());
  return v;
}
std::vector<double> Invalid(const std::vector<EpisodeRecord>& rs) {
  std::vector<double> v;
  for (const auto& r : rs) v.push_back(r.invalid_actions);
  return v;
}

std::string P(double p) {
  if (std::isnan(p)) return "—";
  if (p == 0.0) return "< 1e-300";  // below double's range (e.g. 0 of 200 against 0.99)
  char buf[32];
  if (p >= 1e-3) std::snprintf(buf, sizeof buf, "%.3g", p);
  else std::snprintf(buf, sizeof buf, "%.2e", p);
  // Not significant at 0.05: bold, as the thesis marks them.
  return p >= 0.05 ? "**" + std::string(buf) + "**" : buf;
}

}  // namespace

MethodResult LoadMethodResult(const std::string& dir) {
  MethodResult m;
  m.dir = dir;
  m.id = ReadSummaryIdentity(dir + "/summary.json");
  m.records = ReadEpisodesCsv(EpisodesCsvIn(dir));
  m.summary = Summarize(m.id.method, m.id.scenario, m.id.beta, m.records);
  return m;
}

std::vector<TestRow> CompareMethods(const std::vector<MethodResult>& results) {
  std::vector<TestRow> rows;
  std::vector<std::string> seen;
  for (size_t i = 0; i < results.size(); ++i) {
    const MethodResult& ref = results[i];
    bool first = true;
    for (const auto& s : seen) first = first && s != ref.id.scenario;
    if (!first) continue;
    seen.push_back(ref.id.scenario);
    const double p0 = ref.summary.success_end;
    for (size_t j = i + 1; j < results.size(); ++j) {
      const MethodResult& m = results[j];
      if (m.id.scenario != ref.id.scenario) continue;
      TestRow t;
      t.scenario = ref.id.scenario;
      t.reference = ref.id.method;
      t.method = m.id.method;
      t.success_p = stats::BinomialTest(m.summary.successes, m.summary.episodes, p0, stats::Alternative::kLess);
      t.steps_p = Mwu(Steps(m.records), Steps(ref.records));
      t.residual_p = Mwu(Residual(m.records), Residual(ref.records));
      t.invalid_p = Mwu(Invalid(m.records), Invalid(ref.records));
      t.same_seeds = m.records.size() == ref.records.size();
      for (size_t e = 0; t.same_seeds && e < m.records.size(); ++e) t.same_seeds = m.records[e].seed == ref.records[e].seed;
      rows.push_back(t);
    }
  }
  return rows;
}

std::string FormatComparison(const std::vector<MethodResult>& results, const std::vector<TestRow>& tests) {
  std::vector<EvalSummary> rows;
  // Group by scenario, keeping the first-seen order of scenarios and methods.
  std::vector<std::string> scenarios;
  for (const auto& r : results) {
    bool known = false;
    for (const auto& s : scenarios) known = known || s == r.id.scenario;
    if (!known) scenarios.push_back(r.id.scenario);
  }
  for (const auto& s : scenarios)
    for (const auto& r : results)
      if (r.id.scenario == s) rows.push_back(r.summary);
  std::string md = FormatTable(rows);
  if (tests.empty()) return md;
  md += "\nOne-sided tests against the first method of each scenario (H1: the other method is worse; "
        "**bold**: not significant at 0.05).\n\n";
  md += "| Scenario | Reference | Method | Success rate p (binomial) | Steps to success p (MWU) | Residual entropy p (MWU) | Invalid actions p (MWU) |\n";
  md += "|---|---|---|---:|---:|---:|---:|\n";
  for (const TestRow& t : tests) {
    md += "| " + t.scenario + " | " + t.reference + " | " + t.method + (t.same_seeds ? "" : " (other seeds!)") + " | " +
          P(t.success_p) + " | " + P(t.steps_p) + " | " + P(t.residual_p) + " | " + P(t.invalid_p) + " |\n";
  }
  return md;
}

}  // namespace qs

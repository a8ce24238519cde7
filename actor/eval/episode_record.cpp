#include "actor/eval/episode_record.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace qs {

MeanStd ComputeMeanStd(const std::vector<double>& v) {
  MeanStd r;
  r.n = static_cast<int>(v.size());
  if (v.empty()) {
    r.mean = r.std = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  double sum = 0.0;
  for (double x : v) sum += x;
  r.mean = sum / v.size();
  double ss = 0.0;  // two-pass: no cancellation for tiny residual entropies
  for (double x : v) ss += (x - r.mean) * (x - r.mean);
  r.std = std::sqrt(ss / v.size());
  return r;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q / 100.0 * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

EvalSummary Summarize(const std::string& method, const std::string& scenario, double beta,
                      const std::vector<EpisodeRecord>& records) {
  if (records.empty()) throw std::invalid_argument("Summarize: no episodes");
  EvalSummary s;
  s.method = method;
  s.scenario = scenario;
  s.beta = beta;
  s.episodes = static_cast<int>(records.size());
  s.budget = records.front().budget();
  s.mid = s.budget / 2;
  s.first_seed = records.front().seed;
  if (s.budget < 1) throw std::invalid_argument("Summarize: episodes without steps");
  std::vector<double> steps, residual, invalid, ret;
  int by_mid = 0;
  for (const EpisodeRecord& r : records) {
    if (r.budget() != s.budget) throw std::invalid_argument("Summarize: episodes of different budgets");
    if (r.success()) steps.push_back(r.success_step), ++s.successes;
    by_mid += r.SuccessBy(s.mid);
    residual.push_back(r.h_mu.back());
    invalid.push_back(r.invalid_actions);
    ret.push_back(r.ret);
  }
  s.success_mid = static_cast<double>(by_mid) / s.episodes;
  s.success_end = static_cast<double>(s.successes) / s.episodes;
  s.steps_to_success = ComputeMeanStd(steps);
  s.residual_entropy = ComputeMeanStd(residual);
  s.invalid_actions = ComputeMeanStd(invalid);
  s.ret = ComputeMeanStd(ret);
  std::vector<double> column(records.size());
  for (int t = 0; t <= s.budget; ++t) {
    int ok = 0;
    for (size_t i = 0; i < records.size(); ++i) {
      column[i] = records[i].h_mu[t];
      ok += records[i].SuccessBy(t);
    }
    s.mean_h.push_back(ComputeMeanStd(column).mean);
    s.p5_h.push_back(Percentile(column, 5));
    s.p95_h.push_back(Percentile(column, 95));
    s.success_rate.push_back(static_cast<double>(ok) / s.episodes);
  }
  return s;
}

}  // namespace qs

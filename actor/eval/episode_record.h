// What one evaluation episode yields and the per-method summary of Table 5.1 (thesis §5.1).
//
// Episodes run the fixed budget T (env.max_steps, 512) whatever happens; success is recorded
// when it happens: the first step whose H_mu < beta (env.success_entropy, 0.05). "Mid" is
// t = T/2 (256 for the thesis's budget), the first column of Table 5.1's success rate.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace qs {

struct EpisodeRecord {
  uint64_t seed = 0;
  int success_step = -1;   // first step t (1..T) with H_mu < beta, -1 if never
  int invalid_actions = 0;
  double ret = 0.0;        // return up to the step the env would have ended the episode (success or T)
  double ret_full = 0.0;   // return over all T steps
  std::vector<float> h_mu; // H_mu after the initial observation (index 0) and after each step: T + 1 values

  bool success() const { return success_step >= 0; }
  bool SuccessBy(int t) const { return success_step >= 0 && success_step <= t; }
  int budget() const { return static_cast<int>(h_mu.size()) - 1; }
  double EntropyAt(int t) const { return h_mu.at(t); }
};

struct MeanStd {
  double mean = 0.0, std = 0.0;  // std with ddof = 0 (numpy's default); both NaN over no values
  int n = 0;
};
MeanStd ComputeMeanStd(const std::vector<double>& values);

// numpy.percentile(values, q) with linear interpolation; values need not be sorted. NaN if empty.
double Percentile(std::vector<double> values, double q);

// Table 5.1's row for one method in one scenario, plus the curves of Fig. 5.3.
struct EvalSummary {
  std::string method, scenario;
  int episodes = 0, budget = 0, mid = 0;
  double beta = 0.05;
  uint64_t first_seed = 0;
  double success_mid = 0.0, success_end = 0.0;  // fraction of episodes successful by t = mid / T
  int successes = 0;                            // by T
  MeanStd steps_to_success;                     // over successful episodes only
  MeanStd residual_entropy;                     // H_mu at T
  MeanStd invalid_actions;
  MeanStd ret;
  // Per step t = 0..T: mean, 5th and 95th percentile of H_mu, fraction successful by t.
  std::vector<double> mean_h, p5_h, p95_h, success_rate;
};

// All records must have the same budget (>= 1). std::invalid_argument otherwise.
EvalSummary Summarize(const std::string& method, const std::string& scenario, double beta,
                      const std::vector<EpisodeRecord>& records);

}  // namespace qs

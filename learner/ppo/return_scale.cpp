#include "learner/ppo/return_scale.h"

#include <cmath>

namespace qs {

void ReturnScale::Observe(const RolloutBatch& b, double gamma) {
  const double to_raw = 1.0 / scale();  // behaviour values are in the scaled units of the critic
  double n = 0, mean = 0, m2 = 0;       // this batch's statistics (Welford)
  for (int64_t e = 0; e < b.envs; ++e) {
    double g_next = 0;
    for (int64_t t = b.steps - 1; t >= 0; --t) {
      const int64_t r = b.row(e, t);
      double next;
      if (b.terminated[r]) next = 0;
      else if (b.truncated[r]) next = b.truncation_value[r] * to_raw;
      else if (t == b.steps - 1) next = b.bootstrap_value[e] * to_raw;
      else next = g_next;
      const double g = b.rewards[r] + gamma * next;
      g_next = g;
      n += 1;
      const double d = g - mean;
      mean += d / n;
      m2 += d * (g - mean);
    }
  }
  if (n == 0) return;
  // Chan et al.: merge (count_, mean_, m2_) with (n, mean, m2).
  const double total = count_ + n, delta = mean - mean_;
  mean_ += delta * n / total;
  m2_ += m2 + delta * delta * count_ * n / total;
  count_ = total;
}

float ReturnScale::scale() const {
  if (count_ <= 0) return 1.0f;
  return static_cast<float>(1.0 / std::sqrt(variance() + 1e-8));
}

ReturnStats ReturnScale::ToProto() const {
  ReturnStats s;
  s.set_count(count_);
  s.set_mean(mean_);
  s.set_m2(m2_);
  return s;
}

std::string ReturnScale::Problem(const ReturnStats& s) {
  if (!std::isfinite(s.count()) || !std::isfinite(s.mean()) || !std::isfinite(s.m2())) return "return_stats not finite";
  if (s.count() < 0 || s.m2() < 0) return "return_stats count or m2 below 0";
  return "";
}

void ReturnScale::FromProto(const ReturnStats& s) {
  count_ = s.count();
  mean_ = s.mean();
  m2_ = s.m2();
}

}  // namespace qs

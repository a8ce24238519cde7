#include "learner/ppo/gae.h"

namespace qs {

Advantages ComputeGae(const RolloutBatch& b, double gamma, double lambda, double reward_scale) {
  Advantages out;
  out.advantages.resize(static_cast<size_t>(b.samples()));
  out.returns.resize(static_cast<size_t>(b.samples()));
  for (int64_t e = 0; e < b.envs; ++e) {
    double next_adv = 0;  // A_{t+1}
    for (int64_t t = b.steps - 1; t >= 0; --t) {
      const int64_t r = b.row(e, t);
      const bool ended = b.terminated[r] || b.truncated[r];
      double next_value;
      if (b.terminated[r]) next_value = 0;
      else if (b.truncated[r]) next_value = b.truncation_value[r];
      else if (t == b.steps - 1) next_value = b.bootstrap_value[e];
      else next_value = b.values[r + 1];
      const double delta = reward_scale * b.rewards[r] + gamma * next_value - b.values[r];
      const double adv = delta + (ended ? 0.0 : gamma * lambda * next_adv);
      out.advantages[r] = static_cast<float>(adv);
      out.returns[r] = static_cast<float>(adv + b.values[r]);
      next_adv = adv;
    }
  }
  return out;
}

}  // namespace qs

#include "learner/ppo/ppo_loss.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/nn/categorical.h"

namespace qs {

template <typename T>
PpoLossStats PpoLoss(const PpoLossConfig& cfg, int64_t n, int64_t a, const T* logits, const T* values,
                     const int32_t* actions, const float* old_logp, const float* advantages, const float* returns,
                     T* dlogits, T* dvalues) {
  // Advantage normalisation (a constant: no gradient flows through it).
  double mean = 0, var = 0;
  for (int64_t i = 0; i < n; ++i) mean += advantages[i];
  mean /= static_cast<double>(n);
  for (int64_t i = 0; i < n; ++i) var += (advantages[i] - mean) * (advantages[i] - mean);
  const double std = n > 1 ? std::sqrt(var / static_cast<double>(n - 1)) : 0.0;

  std::vector<T> logp_all(static_cast<size_t>(n * a)), logp(n), ent(n);  // [N, A], [N], [N]
  nn::LogSoftmax<T>(n, a, logits, logp_all.data());
  nn::CategoricalStats<T>(n, a, logp_all.data(), actions, logp.data(), ent.data());

  PpoLossStats s;
  std::vector<T> dlogp(n), dent(n);  // ∂L/∂log π(a), ∂L/∂H per sample
  const double inv_n = 1.0 / static_cast<double>(n), eps = cfg.clip_range;
  for (int64_t i = 0; i < n; ++i) {
    const double adv = cfg.normalize_advantage ? (advantages[i] - mean) / (std + 1e-8) : advantages[i];
    const double log_ratio = static_cast<double>(logp[i]) - old_logp[i];
    const double ratio = std::exp(log_ratio);
    const double clipped = std::clamp(ratio, 1.0 - eps, 1.0 + eps);
    const double surr1 = ratio * adv, surr2 = clipped * adv;
    s.policy_loss -= std::min(surr1, surr2) * inv_n;
    // The gradient flows through the unclipped term when it is the minimum, or when the ratio is
    // inside the clip range (both terms are then the same function of the ratio).
    const bool through = surr1 <= surr2 || (ratio > 1.0 - eps && ratio < 1.0 + eps);
    dlogp[i] = static_cast<T>(through ? -adv * ratio * inv_n : 0.0);
    const double err = static_cast<double>(values[i]) - returns[i];
    s.value_loss += err * err * inv_n;
    dvalues[i] = static_cast<T>(cfg.vf_coef * 2.0 * err * inv_n);
    s.entropy += static_cast<double>(ent[i]) * inv_n;
    dent[i] = static_cast<T>(-cfg.ent_coef * inv_n);
    s.approx_kl += ((ratio - 1.0) - log_ratio) * inv_n;
    s.clip_fraction += (std::abs(ratio - 1.0) > eps ? 1.0 : 0.0) * inv_n;
  }
  s.loss = s.policy_loss + cfg.vf_coef * s.value_loss - cfg.ent_coef * s.entropy;
  std::fill(dlogits, dlogits + n * a, T(0));
  nn::CategoricalBackward<T>(n, a, logp_all.data(), actions, dlogp.data(), dent.data(), dlogits);
  return s;
}

template PpoLossStats PpoLoss<float>(const PpoLossConfig&, int64_t, int64_t, const float*, const float*,
                                     const int32_t*, const float*, const float*, const float*, float*, float*);
template PpoLossStats PpoLoss<double>(const PpoLossConfig&, int64_t, int64_t, const double*, const double*,
                                      const int32_t*, const float*, const float*, const float*, double*, double*);

}  // namespace qs

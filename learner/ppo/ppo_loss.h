// The PPO objective for one minibatch (Schulman et al. 2017; Stable-Baselines3's form, which the
// thesis used):
//   Â = (A - mean A) / (std A + 1e-8)              per minibatch (std unbiased, as torch.std)
//   ρ = exp(log π(a) - log π_old(a))
//   L_clip = -mean(min(ρ Â, clip(ρ, 1-ε, 1+ε) Â))
//   L_value = mean((V - R)²)                        no value clipping (SB3's default)
//   L = L_clip + vf_coef · L_value - ent_coef · mean(H)
// and its gradient with respect to the logits and the values, ready for PolicyNet::Backward.
// Also the diagnostics: approximate KL mean((ρ - 1) - log ρ) and the fraction with |ρ - 1| > ε.
#pragma once

#include <cstdint>

namespace qs {

struct PpoLossConfig {
  double clip_range = 0.2;
  double vf_coef = 0.5;
  double ent_coef = 0.01;
  bool normalize_advantage = true;
};

struct PpoLossStats {
  double loss = 0, policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
};

// logits [N, A], values [N]; actions, old_logp, advantages, returns [N] ->
// dlogits [N, A] and dvalues [N] (overwritten) = ∂L/∂logits, ∂L/∂values.
template <typename T>
PpoLossStats PpoLoss(const PpoLossConfig& cfg, int64_t n, int64_t a, const T* logits, const T* values,
                     const int32_t* actions, const float* old_logp, const float* advantages, const float* returns,
                     T* dlogits, T* dvalues);

}  // namespace qs

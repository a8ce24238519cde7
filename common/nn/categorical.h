// Categorical distribution over A discrete actions, parameterised by logits (the actor head).
//
// Everything is computed from the log-softmax, which is exact for large logits:
//   log p_j = z_j - logsumexp(z),  H = -Σ_j p_j log p_j.
// The backward takes the gradients with respect to the chosen action's log-probability and to the
// entropy (what the PPO loss produces) and accumulates the gradient with respect to the logits:
//   ∂ log p_a / ∂ z_j = [j = a] - p_j,   ∂H / ∂z_j = -p_j (log p_j + H).
#pragma once

#include <cstdint>

#include "common/random.h"

namespace qs::nn {

// logits [N, A] -> logp_all [N, A] (row-wise log-softmax, overwritten).
template <typename T>
void LogSoftmax(int64_t n, int64_t a, const T* logits, T* logp_all);

// logp_all [N, A], actions [N] in [0, A) -> logp [N] (of the action taken), entropy [N].
// Either output may be null.
template <typename T>
void CategoricalStats(int64_t n, int64_t a, const T* logp_all, const int32_t* actions, T* logp, T* entropy);

// dlogp [N], dentropy [N] (either may be null) -> dlogits [N, A] +=.
template <typename T>
void CategoricalBackward(int64_t n, int64_t a, const T* logp_all, const int32_t* actions, const T* dlogp,
                         const T* dentropy, T* dlogits);

// One draw from the distribution with log-probabilities logp_row [A] (inverse CDF on one uniform).
template <typename T>
int32_t SampleCategorical(const T* logp_row, int64_t a, Rng& rng);

// The most probable action (lowest index on ties), for deterministic evaluation.
template <typename T>
int32_t ArgmaxCategorical(const T* logp_row, int64_t a);

}  // namespace qs::nn

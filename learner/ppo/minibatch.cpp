#include "learner/ppo/minibatch.h"

#include <algorithm>
#include <cstring>
#include <numeric>

namespace qs {

std::vector<std::vector<int64_t>> ShuffleSequences(int64_t num_sequences, int64_t per_minibatch, Rng& rng) {
  std::vector<int64_t> order(static_cast<size_t>(num_sequences));
  std::iota(order.begin(), order.end(), int64_t{0});
  for (int64_t i = num_sequences - 1; i > 0; --i)  // Fisher-Yates with qs::Rng: same on every machine
    std::swap(order[i], order[rng.Below(static_cast<uint64_t>(i + 1))]);
  std::vector<std::vector<int64_t>> groups;
  for (int64_t i = 0; i < num_sequences; i += per_minibatch)
    groups.emplace_back(order.begin() + i, order.begin() + std::min(num_sequences, i + per_minibatch));
  return groups;
}

void GatherMinibatch(const RolloutBatch& b, const Advantages& adv, const std::vector<int64_t>& sequences,
                     Minibatch* mb) {
  const int64_t L = b.seq_len, B = static_cast<int64_t>(sequences.size()), n = L * B;
  const int64_t V = b.action_vector_size, H = b.hidden, O = b.obs_size();
  mb->steps = L;
  mb->batch = B;
  mb->obs.resize(static_cast<size_t>(n * O));
  mb->action_vec.resize(static_cast<size_t>(n * V));
  mb->episode_start.resize(n);
  mb->actions.resize(n);
  mb->old_logp.resize(n);
  mb->old_values.resize(n);
  mb->advantages.resize(n);
  mb->returns.resize(n);
  mb->h0.resize(static_cast<size_t>(B * H));
  mb->c0.resize(static_cast<size_t>(B * H));
  const int64_t per_env = b.sequences_per_env();
#pragma omp parallel for schedule(static) if (n * O > (1 << 22))
  for (int64_t j = 0; j < B; ++j) {
    const int64_t seq = sequences[j], e = seq / per_env, t0 = (seq % per_env) * L;
    std::copy(b.seq_h.begin() + seq * H, b.seq_h.begin() + (seq + 1) * H, mb->h0.begin() + j * H);
    std::copy(b.seq_c.begin() + seq * H, b.seq_c.begin() + (seq + 1) * H, mb->c0.begin() + j * H);
    for (int64_t t = 0; t < L; ++t) {
      const int64_t src = b.row(e, t0 + t), dst = t * B + j;
      std::memcpy(mb->obs.data() + dst * O, b.obs.data() + src * O, static_cast<size_t>(O));
      std::copy(b.action_vec.begin() + src * V, b.action_vec.begin() + (src + 1) * V, mb->action_vec.begin() + dst * V);
      mb->episode_start[dst] = b.episode_start[src];
      mb->actions[dst] = b.actions[src];
      mb->old_logp[dst] = b.logp[src];
      mb->old_values[dst] = b.values[src];
      mb->advantages[dst] = adv.advantages[src];
      mb->returns[dst] = adv.returns[src];
    }
  }
}

}  // namespace qs

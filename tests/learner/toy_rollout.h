// Collects RolloutBatches from CueMemoryEnv with PolicyNet::Act, the way an actor does: record
// the observation, the episode-start flag and (at sequence starts) the LSTM state entering the
// step; act; step the env; record reward and termination; bootstrap the last step's value.
// feed_forward sets episode_start on every step, which zeroes the LSTM state before each step
// in the actor and in the learner alike: the same network without memory.
#pragma once

#include <algorithm>
#include <vector>

#include "common/nn/policy_net.h"
#include "learner/ppo/rollout_batch.h"
#include "tests/learner/cue_memory_env.h"

namespace qs::testing {

struct ToyActor {
  std::vector<float> h, c;       // [K, H]
  std::vector<uint8_t> start;    // [K]
  ToyActor(int k, int64_t hidden) : h(k * hidden, 0.0f), c(k * hidden, 0.0f), start(k, 1) {}
};

// Fills batch (already Allocate'd for env.size() envs) and returns the rewards of the episodes
// that ended in it.
inline std::vector<float> CollectRollout(nn::PolicyNet& net, CueMemoryEnv& env, ToyActor& actor, Rng& rng,
                                         bool feed_forward, RolloutBatch* batch) {
  const int K = env.size();
  const int64_t T = batch->steps, H = net.config().lstm_hidden, V = CueMemoryEnv::kVectorSize;
  std::vector<float> av(K * V), logp(K), value(K);
  std::vector<int32_t> action(K);
  std::vector<uint8_t> starts(K);
  std::vector<float> episode_rewards;
  const int64_t plane = batch->image_size * batch->image_size;
  auto view = [&](int64_t t) {  // the K observations of step t, strided across the env-major batch
    nn::ObsView v;
    for (int k = 0; k < 3; ++k) v.images[k] = batch->obs_at(0, t) + k * plane;
    v.image_stride = T * batch->obs_size();
    v.action_vec = av.data();
    return v;
  };
  for (int64_t t = 0; t < T; ++t) {
    for (int e = 0; e < K; ++e) {
      env.Observe(e, av.data() + e * V);
      std::copy(av.begin() + e * V, av.begin() + (e + 1) * V, batch->action_vec.begin() + batch->row(e, t) * V);
      starts[e] = feed_forward ? 1 : actor.start[e];
      batch->episode_start[batch->row(e, t)] = starts[e];
      batch->RecordState(e, t, actor.h.data() + e * H, actor.c.data() + e * H);
    }
    net.Act({view(t), starts.data(), actor.h.data(), actor.c.data(), K},
            {actor.h.data(), actor.c.data(), action.data(), logp.data(), value.data(), nullptr}, nn::ActMode::kSample,
            &rng);
    for (int e = 0; e < K; ++e) {
      const int64_t r = batch->row(e, t);
      bool done = false;
      batch->actions[r] = action[e];
      batch->logp[r] = logp[e];
      batch->values[r] = value[e];
      batch->rewards[r] = env.Step(e, action[e], &done);
      batch->terminated[r] = done;
      actor.start[e] = done;
      if (done) episode_rewards.push_back(batch->rewards[r]);
    }
  }
  // V(next observation) with the state after the last step, without advancing the actor.
  std::vector<uint8_t> blank(K * batch->obs_size(), 0);
  nn::ObsView next = nn::PackedObs(blank.data(), av.data(), batch->image_size);
  for (int e = 0; e < K; ++e) {
    env.Observe(e, av.data() + e * V);
    starts[e] = feed_forward ? 1 : actor.start[e];
  }
  std::vector<float> h2(actor.h), c2(actor.c);
  net.Act({next, starts.data(), actor.h.data(), actor.c.data(), K},
          {h2.data(), c2.data(), action.data(), logp.data(), batch->bootstrap_value.data(), nullptr},
          nn::ActMode::kGreedy, nullptr);
  return episode_rewards;
}

}  // namespace qs::testing

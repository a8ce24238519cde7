// A task that needs memory, for the PPO+LSTM test: a cue shown only on an episode's first step
// decides which action is rewarded on its last step.
//
// Episode of `horizon` steps. The action vector (the observation the test uses; images are
// blank) holds, at step 0 only, a one-hot cue c in {0, 1} at index c; at every step index 8 is
// the time remaining, so a policy always knows when the decision step is, but only memory can
// tell it the cue. On the last step the reward is 1 if the action is c, else 0; no other step is
// rewarded; the episode then terminates. A memoryless policy earns at most 0.5 per episode, a
// policy with memory 1.
#pragma once

#include <cstdint>
#include <vector>

#include "common/random.h"

namespace qs::testing {

class CueMemoryEnv {
 public:
  static constexpr int kVectorSize = 9;

  CueMemoryEnv(int num_envs, int horizon, uint64_t seed) : horizon_(horizon), rng_(seed), t_(num_envs), cue_(num_envs) {
    for (int e = 0; e < num_envs; ++e) Reset(e);
  }
  int size() const { return static_cast<int>(t_.size()); }

  // av [9]: env e's current observation.
  void Observe(int e, float* av) const {
    for (int j = 0; j < kVectorSize; ++j) av[j] = 0;
    if (t_[e] == 0) av[cue_[e]] = 1;
    av[8] = 1.0f - static_cast<float>(t_[e]) / horizon_;
  }
  // Steps env e; resets it when the episode ends (terminated is then true).
  float Step(int e, int action, bool* terminated) {
    float reward = 0;
    *terminated = t_[e] == horizon_ - 1;
    if (*terminated) {
      reward = action == cue_[e] ? 1.0f : 0.0f;
      Reset(e);
    } else {
      ++t_[e];
    }
    return reward;
  }

 private:
  void Reset(int e) {
    t_[e] = 0;
    cue_[e] = static_cast<int>(rng_.Below(2));
  }
  int horizon_;
  Rng rng_;
  std::vector<int> t_, cue_;
};

}  // namespace qs::testing

// A task that needs memory, for the PPO + LSTM tests: a cue shown only on the first step of a
// cycle of `horizon` steps decides which action is rewarded on its last step. An Env (actor/env/env.h),
// so it runs through the production RolloutCollector and BatchedEnv, as training does.
//
// The images are blank (image_size x image_size zeros). The action vector holds, at step 0 of
// a cycle only, a one-hot cue c in {0, 1} at index c; at every step index 8 is the time remaining
// 1 - t / horizon, so a policy always knows when the decision step is, but only memory can tell
// it the cue. On the last step the reward is 1 if the action is c, else 0; no other step is
// rewarded. A memoryless policy earns at most 0.5 per cycle, a policy with memory 1.
//
// Normally a cycle is one episode (terminated on its last step). With memoryless, every step
// terminates an episode of its own while the cycle goes on across the resets, so the collector
// and the learner zero the LSTM state before every step: the same network without memory.
#pragma once

#include <cstdint>
#include <stdexcept>

#include "actor/env/env.h"
#include "common/random.h"

namespace qs::testing {

class CueMemoryEnv : public Env {
 public:
  static constexpr int kTimeIndex = 8;  // of the action vector

  CueMemoryEnv(int horizon, int image_size, bool memoryless = false)
      : horizon_(horizon), memoryless_(memoryless) {
    obs_.Resize(image_size);
  }

  const Observation& Reset(uint64_t seed) override {
    if (!memoryless_) t_ = 0;                                // every episode is one cycle
    if (t_ == 0) cue_ = static_cast<int>(Rng(seed).Below(2));  // a new cycle
    steps_ = 0;
    done_ = false;
    Observe();
    return obs_;
  }

  StepResult Step(int action) override {
    if (done_) throw std::logic_error("CueMemoryEnv::Step after the episode ended");
    StepResult r;
    const bool last = t_ == horizon_ - 1;
    r.reward = last && action == cue_ ? 1.0f : 0.0f;
    t_ = last ? 0 : t_ + 1;
    r.terminated = done_ = last || memoryless_;
    r.info.step = ++steps_;
    Observe();
    r.observation = &obs_;
    return r;
  }

  const Observation& observation() const override { return obs_; }
  const Pose& pose() const override { return pose_; }
  int step_count() const override { return steps_; }

  // True if row r of a batch this env filled is a decision step (its time remaining is 1 / horizon).
  static bool IsDecisionStep(const float* action_vector, int horizon) {
    return action_vector[kTimeIndex] == 1.0f - static_cast<float>(horizon - 1) / horizon;
  }

 private:
  void Observe() {
    obs_.action_vector.fill(0.0f);
    if (t_ == 0) obs_.action_vector[cue_] = 1.0f;
    obs_.action_vector[kTimeIndex] = 1.0f - static_cast<float>(t_) / horizon_;
  }

  int horizon_;
  bool memoryless_;
  int t_ = 0, cue_ = 0, steps_ = 0;
  bool done_ = true;
  Observation obs_;
  Pose pose_;
};

}  // namespace qs::testing

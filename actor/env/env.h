// The interface of one environment as the batched runner (BatchedEnv) and the rollout collector
// see it, in the manner of envpool's core/env.h: one episode at a time, Reset(seed) and then
// Step(action) until a result is terminated or truncated. SearchEnv (the thesis's POMDP) is the
// production env; small tasks (e.g. the memory task of the PPO tests) implement it too, so that
// they run through the same collector as training does.
//
// References returned by Reset/Step/observation() stay valid until the next Reset/Step. Not
// thread-safe; distinct envs may run on distinct threads.
#pragma once

#include <cstdint>

#include "actor/env/observation.h"
#include "actor/world/world.h"

namespace qs {

struct StepInfo {
  double mean_entropy = 1.0;        // H_mu after this step
  double mutual_information = 0.0;  // bits gained this step (Eq. 2.5)
  bool invalid = false;             // the action would have collided and was not executed
  bool success = false;             // H_mu < success_entropy
  Pose pose;                        // pose after this step
  int step = 0;                     // steps taken in this episode, this one included
};

struct StepResult {
  const Observation* observation = nullptr;
  float reward = 0.0f;
  bool terminated = false;
  bool truncated = false;
  StepInfo info;
};

class Env {
 public:
  virtual ~Env() = default;
  // Starts the episode of this seed; returns its first observation.
  virtual const Observation& Reset(uint64_t seed) = 0;
  // One step; stepping a finished episode throws std::logic_error.
  virtual StepResult Step(int action) = 0;
  virtual const Observation& observation() const = 0;  // the latest observation
  virtual const Pose& pose() const = 0;                // the agent's pose now
  virtual int step_count() const = 0;                  // steps taken in this episode
};

}  // namespace qs

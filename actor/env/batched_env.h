// K envs (env.h; SearchEnvs in training) stepped together on a thread pool, finished episodes
// reset automatically.
//
// Step(actions) steps env k with actions[k] on the pool and returns one StepResult per env.
// When an episode ends (terminated or truncated), that env is reset at once to the next seed of
// its sequence: results[k] keeps the final step's reward, flags and info (EnvPool / Gym vector-env
// convention) while results[k].observation is already the first observation of the new episode;
// final_observation(k) keeps the last observation of the episode that ended (a learner bootstraps
// truncated episodes from its value). Episode seeds: env k's j-th episode uses
// seed_base + k + j * K, so no two envs (and, given disjoint bases, no two actors) play the same
// world. Not thread-safe itself; the envs are stepped in parallel inside.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "actor/env/env.h"
#include "proto/env_config.pb.h"
#include "common/thread_pool.h"

namespace qs {

// Makes one env; called num_envs times, on the constructing thread.
using EnvFactory = std::function<std::unique_ptr<Env>()>;

class BatchedEnv {
 public:
  // num_threads workers besides the caller (0: step on the calling thread).
  BatchedEnv(const EnvFactory& make_env, int num_envs, uint64_t seed_base, int num_threads);
  // num_envs SearchEnvs of the scenario (ConfigError for a bad scenario or env config) that
  // compute the images `inputs` names (SearchEnv).
  BatchedEnv(const ScenarioConfig& scenario, const EnvConfig& env, int num_envs, uint64_t seed_base, int num_threads,
             const ObservationInputs& inputs = {});

  int size() const { return static_cast<int>(envs_.size()); }
  // Resets every env to its first seed; returns their observations.
  std::vector<const Observation*> Reset();
  // The same from a new seed base (env k's j-th episode then uses seed_base + k + j * K).
  std::vector<const Observation*> Reset(uint64_t seed_base);
  const std::vector<StepResult>& Step(const std::vector<int>& actions);

  Env& env(int k) { return *envs_[k]; }
  const Env& env(int k) const { return *envs_[k]; }
  uint64_t current_seed(int k) const { return seeds_[k]; }
  uint64_t seed_base() const { return seed_base_; }
  // The last observation of env k's most recently finished episode (valid after a Step whose
  // result for k was terminated or truncated, until k's next episode ends).
  const Observation& final_observation(int k) const { return final_obs_[k]; }
  int episodes_started(int k) const { return episodes_[k]; }

 private:
  uint64_t SeedFor(int k, int episode) const;

  std::vector<std::unique_ptr<Env>> envs_;
  std::vector<uint64_t> seeds_;
  std::vector<int> episodes_;
  std::vector<StepResult> results_;
  std::vector<Observation> final_obs_;
  uint64_t seed_base_;
  ThreadPool pool_;
};

}  // namespace qs

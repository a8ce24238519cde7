// Runs an evaluation: one episode per seed, every episode the full budget, in parallel.
//
// Episodes are split into groups of the policy's batch size K, in seed order; the groups run on a
// ThreadPool, each on its own SearchEnvs. The env's own termination at success is switched off
// (success_entropy 0 inside) so that every episode runs env.max_steps steps as in the thesis
// (§5.1); success is recorded against the configured beta instead. Results are in seed order
// and, for the baselines and the argmax network, do not depend on the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "actor/env/search_env.h"
#include "actor/eval/episode_record.h"
#include "actor/eval/eval_policy.h"

namespace qs {

// Watches one episode as it runs (videos, trajectory figures). Called on the worker's thread.
class EpisodeObserver {
 public:
  virtual ~EpisodeObserver() = default;
  virtual void OnReset(const SearchEnv& env) = 0;
  // After step t (1-based) with the action taken.
  virtual void OnStep(const SearchEnv& env, int action, const StepResult& result) = 0;
  virtual void OnEnd(const SearchEnv& env) = 0;
};

struct EvalOptions {
  ScenarioConfig scenario;
  EnvConfig env;
  std::vector<uint64_t> seeds;
  int threads = 1;  // threads in all, the caller included
  // Called after each finished group with (episodes done, total); from worker threads, serialised.
  std::function<void(int, int)> progress;
  // For the episode at index i of seeds: an observer, or null for none.
  std::function<std::unique_ptr<EpisodeObserver>(int)> observer;
};

// The seeds of an evaluation: first + i for i < episodes. ConfigError if they leave the
// evaluation range [eval_base, eval_base + eval_range) of cfg.seeds (so they never overlap the
// training seeds) or episodes < 1.
std::vector<uint64_t> EvalSeeds(const SeedConfig& seeds, uint64_t first, int episodes);

std::vector<EpisodeRecord> RunEvaluation(const EvalOptions& options, PolicyFactory& factory);

}  // namespace qs

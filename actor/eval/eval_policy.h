// The policies qs-eval can evaluate, behind one batched interface.
//
// An evaluation runs groups of K episodes in lockstep (every episode runs the whole budget, so
// the K envs of a group stay aligned); a PolicyFactory makes one EvalPolicy per group, possibly
// from several threads at once. K is 1 for the baselines and larger for the network, whose Act
// is batched over envs.
//   "random"  RandomPolicy, seeded from each episode's world seed
//   "greedy"  the privileged greedy (GreedyDecide)
//   otherwise a path to a PolicyWeights file (common/nn/weights_io.h) for the network described
//            by the run config's `network`; Act with the LSTM state carried across the episode,
//            argmax of the logits by default (ActMode::kGreedy, the deterministic evaluation of
//            Stable-Baselines3 that the thesis used), or sampling when asked.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "actor/env/search_env.h"
#include "common/config/config_fwd.h"

namespace qs {

class EvalPolicy {
 public:
  virtual ~EvalPolicy() = default;
  // A new group of episodes: envs were just Reset to the worlds seeds[k].
  virtual void Begin(const std::vector<SearchEnv*>& envs, const std::vector<uint64_t>& seeds) = 0;
  // actions[k] for env k's current step (actions has envs.size() entries).
  virtual void Act(const std::vector<SearchEnv*>& envs, std::vector<int>* actions) = 0;
};

class PolicyFactory {
 public:
  virtual ~PolicyFactory() = default;
  virtual std::unique_ptr<EvalPolicy> Make() = 0;  // thread-safe
  virtual int batch() const = 0;                   // K, envs per group
  virtual const std::string& name() const = 0;     // method name in tables and folder names
};

struct PolicySpec {
  std::string policy;          // "random", "greedy" or a weights file path
  bool sample = false;         // network only: sample from the policy instead of argmax
  uint64_t sample_seed = 1;    // network only: with each episode's world seed, its sampling stream
  int batch = 8;               // network only: K
  std::string name;            // overrides the method name (default: "random", "greedy", file stem)
};

// ConfigError for an empty policy; IoError naming the file for a weights file that cannot be
// read or parsed (truncated, not a PolicyWeights); ConfigError naming the file and the first
// mismatching tensor for weights of another network layout (nn::LayoutError rethrown).
std::unique_ptr<PolicyFactory> MakePolicyFactory(const PolicySpec& spec, const RunConfig& cfg);

}  // namespace qs

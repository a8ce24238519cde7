#include "actor/eval/runner.h"

#include <mutex>

#include "common/config/env_config.h"
#include "common/error.h"
#include "common/thread_pool.h"
#include "proto/config.pb.h"

namespace qs {

std::vector<uint64_t> EvalSeeds(const SeedConfig& s, uint64_t first, int episodes) {
  if (episodes < 1) throw ConfigError("--episodes " + std::to_string(episodes) + ": must be >= 1");
  const uint64_t lo = s.eval_base(), hi = s.eval_base() + s.eval_range();
  if (first < lo || first >= hi || static_cast<uint64_t>(episodes) > hi - first)
    throw ConfigError("--seed-base " + std::to_string(first) + " with " + std::to_string(episodes) +
                      " episodes leaves the evaluation seed range [" + std::to_string(lo) + ", " + std::to_string(hi) +
                      ") (seeds.eval_base, seeds.eval_range)");
  std::vector<uint64_t> out(episodes);
  for (int i = 0; i < episodes; ++i) out[i] = first + i;
  return out;
}

std::vector<EpisodeRecord> RunEvaluation(const EvalOptions& o, PolicyFactory& factory) {
  const int n = static_cast<int>(o.seeds.size());
  const int k = factory.batch();
  const int groups = (n + k - 1) / k;
  const double beta = o.env.success_entropy();
  EnvConfig env_cfg = o.env;
  env_cfg.set_success_entropy(0.0f);  // never terminate: the thesis runs the whole budget
  ValidateEnv(env_cfg);
  const int budget = env_cfg.max_steps();

  std::vector<EpisodeRecord> records(n);
  std::mutex progress_mutex;
  int done = 0;
  ThreadPool pool(std::max(0, std::min(o.threads, groups) - 1));
  pool.ParallelFor(groups, [&](int g) {
    const int first = g * k, count = std::min(k, n - first);
    std::vector<std::unique_ptr<SearchEnv>> owned;
    std::vector<SearchEnv*> envs;
    std::vector<uint64_t> seeds;
    std::vector<std::unique_ptr<EpisodeObserver>> observers;
    for (int i = 0; i < count; ++i) {
      owned.push_back(std::make_unique<SearchEnv>(o.scenario, env_cfg));
      envs.push_back(owned.back().get());
      seeds.push_back(o.seeds[first + i]);
      observers.push_back(o.observer ? o.observer(first + i) : nullptr);
    }
    for (int i = 0; i < count; ++i) {
      envs[i]->Reset(seeds[i]);
      EpisodeRecord& r = records[first + i];
      r.seed = seeds[i];
      r.h_mu.reserve(budget + 1);
      r.h_mu.push_back(static_cast<float>(envs[i]->belief().mean_entropy()));
      if (r.h_mu[0] < beta) r.success_step = 0;  // already below beta (degenerate worlds)
      if (observers[i]) observers[i]->OnReset(*envs[i]);
    }
    std::unique_ptr<EvalPolicy> policy = factory.Make();
    policy->Begin(envs, seeds);
    std::vector<int> actions(count, kNothing);
    for (int t = 1; t <= budget; ++t) {
      policy->Act(envs, &actions);
      for (int i = 0; i < count; ++i) {
        const StepResult res = envs[i]->Step(actions[i]);
        EpisodeRecord& r = records[first + i];
        // The training episode ends at success: its return stops there (success step included).
        if (!r.success()) r.ret += res.reward;
        r.ret_full += res.reward;
        r.invalid_actions += res.info.invalid;
        r.h_mu.push_back(static_cast<float>(res.info.mean_entropy));
        if (!r.success() && res.info.mean_entropy < beta) r.success_step = t;
        if (observers[i]) observers[i]->OnStep(*envs[i], actions[i], res);
      }
    }
    for (int i = 0; i < count; ++i)
      if (observers[i]) observers[i]->OnEnd(*envs[i]);
    if (o.progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      done += count;
      o.progress(done, n);
    }
  });
  return records;
}

}  // namespace qs

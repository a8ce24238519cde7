#include "deploy/apps/bench/run_chunks.h"

#include "actor/env/batched_env.h"
#include "actor/service/rollout_collector.h"
#include "common/config/scenario.h"
#include "common/nn/network_config.h"
#include "common/nn/policy_net.h"
#include "common/nn/weights_io.h"
#include "deploy/apps/bench/report.h"
#include "proto/config.pb.h"

namespace qs::bench {

CollectedRollouts CollectRollouts(const RunConfig& cfg, const std::string& weights_path, int envs, int batches) {
  const nn::PolicyNetConfig net_cfg = nn::FromProto(cfg.network());
  const int64_t L = cfg.ppo().seq_len();
  nn::PolicyNet net(net_cfg);
  if (!weights_path.empty()) nn::LoadWeightsProto(nn::LoadWeightsFile(weights_path), &net);
  BatchedEnv benv(ResolveScenario(cfg.scenario()), cfg.env(), envs, cfg.seeds().train_base(), 0, net_cfg.inputs);
  RolloutCollector collector(&benv, &net, 11);
  CollectedRollouts out;
  out.batches.resize(static_cast<size_t>(batches));
  std::vector<FinishedEpisode> finished;
  for (RolloutBatch& b : out.batches) {
    b.Allocate(envs, L, L, net_cfg.image_size, net_cfg.action_vector_size, net_cfg.state_size(),
               net_cfg.inputs.channels());
    const double t0 = NowSeconds();
    collector.Collect(&b, &finished);
    out.collect_us_per_step.push_back((NowSeconds() - t0) * 1e6 / (envs * L));
  }
  return out;
}

}  // namespace qs::bench

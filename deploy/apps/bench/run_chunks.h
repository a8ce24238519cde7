// Rollouts of a real run for the benchmarks that need what actors really send (qs-bench codec,
// qs-bench transport --policy): one actor's work on the calling thread, as qs-actor does it.
#pragma once

#include <string>
#include <vector>

#include "common/config/config_fwd.h"
#include "common/rollout/rollout_batch.h"

namespace qs::bench {

struct CollectedRollouts {
  std::vector<RolloutBatch> batches;       // each K envs x seq_len steps
  std::vector<double> collect_us_per_step;  // RolloutCollector::Collect's time of each batch
};

// A RolloutCollector over `envs` envs of cfg's scenario, acting with the weights in weights_path
// (PolicyWeights; "" for the initialised network), collects `batches` batches of seq_len steps.
// Runs on the OpenMP threads the caller has set.
CollectedRollouts CollectRollouts(const RunConfig& cfg, const std::string& weights_path, int envs, int batches);

}  // namespace qs::bench

// A run's folder on disk, the one layout every trainer writes (docs/training.md):
//   <dir>/config.pbtxt          the RunConfig, protobuf text format
//   <dir>/metrics.jsonl         one JSON line per update (metrics_log.h)
//   <dir>/tb/                   TensorBoard event files
//   <dir>/checkpoints/          ckpt-<version>.pb and weights.pb (checkpoint_store.h)
//   <dir>/rollouts/             recorded chunks and episodes (learner/replay/rollout_store.h)
//   <dir>/validation/           qs-train --eval-every: v<version>.pb results and qs-eval's folders
//                               (validation_results.h)
//   <dir>/best/                 the best policy on the validation worlds so far, a model folder
#pragma once

#include <string>

#include "common/config/config_fwd.h"

namespace qs {

struct RunFolder {
  std::string dir;

  // Creates dir and dir/checkpoints and writes config.pbtxt. IoError naming the path that could
  // not be created or written.
  static RunFolder Create(const std::string& dir, const RunConfig& cfg);

  std::string config() const { return dir + "/config.pbtxt"; }
  std::string metrics() const { return dir + "/metrics.jsonl"; }
  std::string tensorboard() const { return dir + "/tb"; }
  std::string checkpoints() const { return dir + "/checkpoints"; }
  std::string weights() const { return dir + "/checkpoints/weights.pb"; }  // what qs-eval --policy reads
  std::string rollouts() const { return dir + "/rollouts"; }
  std::string validation() const { return dir + "/validation"; }
  std::string best() const { return dir + "/best"; }
};

}  // namespace qs

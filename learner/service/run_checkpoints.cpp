#include "learner/service/run_checkpoints.h"

#include <spdlog/spdlog.h>

#include <fstream>
#include <optional>
#include <vector>

#include "common/error.h"
#include "common/nn/weights_io.h"
#include "learner/service/metrics_log.h"
#include "proto/config.pb.h"

namespace qs {

RunCheckpoints::RunCheckpoints(const RunFolder& folder, int keep)
    : store_(folder.checkpoints(), keep), weights_path_(folder.weights()) {}

int64_t RunCheckpoints::Begin(bool resume, const std::string& run_id, PpoUpdater* updater) {
  if (!resume) {
    if (!store_.List().empty()) {
      throw ConfigError("run '" + run_id + "' already has checkpoints in " + store_.dir() +
                        ": pass --resume to continue it, or choose another --run");
    }
    return 0;
  }
  std::vector<std::string> skipped;
  const auto loaded = store_.LoadLatest(&updater->net().layout(), &skipped);
  for (const auto& s : skipped) spdlog::warn("skipped checkpoint {}", s);
  if (!loaded) throw IoError("--resume: no usable checkpoint in " + store_.dir());
  const int64_t update = Restore(loaded->checkpoint, updater).update_count;
  spdlog::info("resumed from {}: policy v{}, update {}, {} env steps", loaded->path, updater->version(), update,
               updater->env_steps());
  return update;
}

int64_t RunCheckpoints::WarmStart(const std::string& model_dir, PpoUpdater* updater) {
  const std::string weights = model_dir + "/weights.pb", metrics = model_dir + "/metrics.jsonl";
  const PolicyWeights w = nn::LoadWeightsFile(weights);
  std::vector<TrainingMetrics> lines;
  try {
    lines = ReadMetricsFile(metrics);
  } catch (const IoError& e) {
    throw IoError(std::string("--warm-start: ") + e.what());
  }
  if (lines.empty() || lines.back().env_steps() <= 0)
    throw IoError("--warm-start: the last line of " + metrics + " has no env_steps");
  const int64_t env_steps = lines.back().env_steps(), update = static_cast<int64_t>(lines.back().update());
  // The return scale goes on from the last line's statistics: started afresh, it would be the
  // first batch's alone, and the critic's targets would change scale at the warm start.
  const bool scaled = updater->config().normalize_reward(), carried = scaled && lines.back().has_return_stats();
  if (carried) {
    if (const std::string why = ReturnScale::Problem(lines.back().return_stats()); !why.empty())
      throw IoError("--warm-start: the last line of " + metrics + ": " + why);
  }
  const uint64_t version = nn::LoadWeightsProto(w, &updater->net());
  updater->Restore(version, env_steps);
  if (carried) {
    updater->return_scale().FromProto(lines.back().return_stats());
  } else if (scaled) {
    spdlog::warn("warm start from {}: its metrics.jsonl has no return_stats (written before they were logged); "
                 "the return scale starts afresh", model_dir);
  }
  spdlog::info("warm start from {}: policy v{}, update {}, {} env steps; Adam moments start at zero", model_dir,
               version, update, env_steps);
  return update;
}

void RunCheckpoints::Save(const PpoUpdater& updater, const RunConfig& cfg, int64_t update) {
  store_.Save(updater, cfg, LearnerState{update, std::nullopt});
  nn::SaveWeightsFile(weights_path_, nn::ToWeightsProto(updater.net(), updater.version()));
}

}  // namespace qs

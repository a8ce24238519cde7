// What a trainer reports after each update, in one format for the distributed learner and the
// in-process trainer: a TrainingMetrics message (proto/metrics.proto), written as one JSON line
// to <run>/metrics.jsonl and as TensorBoard scalars to <run>/tb/. The learner also publishes
// the same message on qs/metrics.
#pragma once

#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "common/io/tensorboard.h"
#include "learner/ppo/ppo_updater.h"
#include "learner/service/run_folder.h"
#include "proto/episode.pb.h"
#include "proto/metrics.pb.h"

namespace qs {

// metrics.jsonl, the one format of a run's metrics (docs/training.md "metrics.jsonl"): each line is
// a TrainingMetrics printed by protobuf's JSON printer with the proto field names and every field
// present (the nested messages dropped, rejected, recording and episodes always; validation on
// the lines that carry one). By the proto3 JSON mapping, 64-bit integers are JSON strings.
std::string ToMetricsLine(const TrainingMetrics& m);
// Parses one such line. IoError "<where>: <problem>" for text that is not one.
TrainingMetrics ParseMetricsLine(const std::string& line, const std::string& where);
// Every non-empty line of a metrics.jsonl. IoError naming the file (and the line) on a bad one.
std::vector<TrainingMetrics> ReadMetricsFile(const std::string& path);

// The update's own figures: version, env steps, losses, KL, clip fraction, explained variance,
// learning rate, grad norm, reward scale, samples/s.
void FillUpdateStats(const UpdateStats& s, TrainingMetrics* m);

// Episodes that ended since the last metrics message: their means.
class EpisodeWindow {
 public:
  void Add(double episode_return, bool success, double final_entropy, int invalid_actions, int steps);
  void Add(const EpisodeSummary& s);
  uint32_t count() const { return n_; }
  void Fill(EpisodeStats* out) const;  // episodes = 0 and no means when empty
  void Clear() { *this = EpisodeWindow{}; }

 private:
  uint32_t n_ = 0;
  double ret_ = 0, success_ = 0, entropy_ = 0, invalid_ = 0, steps_ = 0;
};

class MetricsLog {
 public:
  // Appends to folder.metrics() and opens a new event file under folder.tensorboard(); a resumed
  // run marks the session start at resumed_at_steps. IoError if the log cannot be opened.
  MetricsLog(const RunFolder& folder, std::optional<int64_t> resumed_at_steps);

  // One JSON line (flushed) and the TensorBoard scalars at m.env_steps(); a validation result's
  // scalars at the env steps of the checkpoint it evaluated.
  void Write(const TrainingMetrics& m);

 private:
  std::string path_;
  std::ofstream jsonl_;
  io::TensorBoardWriter tb_;
};

}  // namespace qs

// qs-train --eval-every N: the run judged on its validation worlds while it trains, and the best
// policy so far kept beside the last one (Stable-Baselines3's EvalCallback, as its users expect).
//
// Every N updates the launcher's loop hands the update's policy version to OnUpdate. Once the
// learner has saved that version's checkpoint, Poll copies its weights out (checkpoints are
// pruned) and starts `qs-eval --nice 19 --threads 1` on them: episodes on the validation worlds
// (seeds.validation_base.., never the evaluation seeds 1-200), sampled or argmax, so the training
// keeps its pace. When it is done, the result (ValidationResult) goes to
// <run>/validation/v<version>.pb, which the learner reports in its next update's metrics
// (metrics.jsonl, TensorBoard, qs/metrics; learner/service/validation_results.h), and a result
// better than every earlier one replaces <run>/best/ (weights.pb, config.pbtxt, validation.json):
// a model folder that qs-eval --policy and --warm-start read. Better: a higher success by
// t = 256, then by t = 512, then fewer steps to success (the order of the thesis's goals).
// One evaluation at a time: a version that comes due while one runs replaces an older pending one.
// Not thread-safe; the launcher's loop owns it.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <optional>
#include <string>

#include "proto/config.pb.h"
#include "proto/metrics.pb.h"

namespace qs {

struct ValidationOptions {
  int every = 0;         // updates between evaluations; 0: no validation
  int episodes = 50;
  bool sample = true;    // the headline mode; false: argmax
  std::string bin_dir;   // where qs-eval is
};

// ConfigError naming the flag: every in 1.., a multiple of checkpoint_every (only checkpoints can
// be evaluated); episodes 1..validation_range; qs-eval present in bin_dir.
void ValidateValidationOptions(const ValidationOptions& o, int checkpoint_every, const RunConfig& cfg);

// Whether a beats b (nullopt b: always).
bool BetterValidation(const ValidationResult& a, const std::optional<ValidationResult>& b);

class Validator {
 public:
  Validator(ValidationOptions o, RunConfig cfg, std::string run_dir);
  ~Validator();  // kills an evaluation still running
  Validator(const Validator&) = delete;
  Validator& operator=(const Validator&) = delete;

  bool enabled() const { return o_.every > 0; }
  void OnUpdate(const TrainingMetrics& m);
  // Collects a finished evaluation and starts the pending one once its checkpoint exists.
  // Never blocks; an evaluation that fails is logged (its log named) and the run goes on.
  void Poll();
  // At the end of the run: waits for the running evaluation and runs the pending one.
  void Finish();
  const std::optional<ValidationResult>& best() const { return best_; }

 private:
  struct Due {
    uint64_t version = 0;
    int64_t env_steps = 0;
    double wall_time_s = 0;
  };
  bool Start(const Due& d);  // false while its checkpoint is not there yet
  void Collect(int wait_status);
  std::string EvalDir(uint64_t version) const;

  ValidationOptions o_;
  RunConfig cfg_;
  std::string run_dir_;
  std::optional<Due> pending_;
  std::optional<Due> running_;
  pid_t pid_ = -1;
  std::optional<ValidationResult> best_;
};

}  // namespace qs

// The hand-over of validation results from qs-train's validator (deploy/apps/train/validator.h) to the
// learner, which reports each in the next update's TrainingMetrics (metrics.jsonl, TensorBoard,
// qs/metrics): one file per evaluated checkpoint, <run>/validation/v<version, 12 digits>.pb, a
// serialised ValidationResult written under a temporary name and renamed, so a reader sees it
// whole or not at all. Files, not a topic: the validator runs beside the learner on its host
// (qs-train), and a file outlives either process, so a resumed learner knows what was reported.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "proto/metrics.pb.h"

namespace qs {

// Writes dir/v<version>.pb atomically (creating dir). IoError naming the file on failure.
void WriteValidationResult(const std::string& dir, const ValidationResult& result);

// The result with the highest policy version above `after` in dir, if any (a missing dir: none).
// A file that does not parse is skipped with a warning: a report lost, never a learner stopped.
std::optional<ValidationResult> NewestValidationResult(const std::string& dir, uint64_t after);

}  // namespace qs

// Learner checkpoints: save, find the newest good one, restore it bit-identically.
//
// A checkpoint (proto/checkpoint.proto) holds the weights, Adam's moments and step count, the
// policy version, env steps and update count, the updater's and the learner's random streams, the
// full RunConfig and the wall time: restoring it into a fresh PpoUpdater built from the same
// RunConfig gives the same parameters, the same next learning rate and the same next minibatch
// shuffle, so the next Update produces the weights the uninterrupted run would have.
//
// Files: <dir>/ckpt-<policy version, 12 digits>.pb, each written under <name>.tmp, fsynced,
// renamed, and the folder fsynced. What a crash leaves, at any moment:
//   before the rename  the previous checkpoints, intact, and perhaps a stale .tmp (ignored by
//                      LoadLatest, removed by the next Save);
//   after the rename   the new file complete (its bytes were synced before its name);
//   while pruning      the new file and some older ones not yet deleted.
// Every file ends with a CRC-32C of its content (file_crc32c), so a file damaged later (bit rot,
// a partial copy) is detected rather than restored: LoadLatest skips it with a warning and takes
// the next older one. Saving the same version twice (an update that was skipped does not move
// the version) replaces the file atomically.
//
// Pruning keeps the new file and the keep_last - 1 newest older ones. Files with a higher version
// than the one just saved (left by a run that was resumed from an older checkpoint because the
// newest was damaged) are not touched: they are the only trace of what happened.
// Errors about a file are one-line IoErrors naming the file and the problem. Not thread-safe;
// one learner per folder.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/nn/param_layout.h"
#include "learner/ppo/ppo_updater.h"
#include "proto/checkpoint.pb.h"
#include "proto/config.pb.h"

namespace qs {

// What the learner keeps beside the updater and wants back on resume.
struct LearnerState {
  int64_t update_count = 0;                       // updates run, applied or skipped
  std::optional<std::array<uint64_t, 4>> rng;     // the learner's Rng::GetState, if it has one
};

// The checkpoint of updater's current state (weights version = updater.version()).
Checkpoint MakeCheckpoint(const PpoUpdater& updater, const RunConfig& run, const LearnerState& learner);

// What can be wrong with a checkpoint, by the part of it that is wrong.
enum class CheckpointProblem { kNone, kWeights, kOptimizer, kCounters, kRandomState, kReturnStats, kRunConfig };
const char* CheckpointProblemName(CheckpointProblem p);

// kNone if the checkpoint is self-consistent, else the first problem (its description in
// *detail): weights fit their own layout (hash, names, shapes, offsets, count, finite) and, if
// expected is given, that layout too; Adam
// moments have one finite value per parameter (v >= 0); the version matches the weights'; counters
// are non-negative; random states are 4 words, not all zero; return statistics finite, count and
// m2 >= 0; the run config is present.
[[nodiscard]] CheckpointProblem CheckCheckpoint(const Checkpoint& ckpt, const nn::ParamLayout* expected,
                                              std::string* detail);

// Puts weights, Adam moments and step, the updater's random stream, version and env steps into
// updater and returns the learner's part. Checks everything first (CheckCheckpoint against
// updater's network, Adam's size) and changes nothing on failure: nn::LayoutError naming the
// problem. The updater should be built from ckpt.run() (its ppo and network sections).
LearnerState Restore(const Checkpoint& ckpt, PpoUpdater* updater);

// The file's bytes: ckpt serialised, then field file_crc32c over those bytes.
std::string EncodeCheckpointFile(const Checkpoint& ckpt);
// Parses and checks (CRC, CheckCheckpoint). IoError "<name>: <problem>".
Checkpoint DecodeCheckpointFile(std::string_view bytes, const std::string& name,
                                const nn::ParamLayout* expected = nullptr);
Checkpoint ReadCheckpointFile(const std::string& path, const nn::ParamLayout* expected = nullptr);

class CheckpointStore {
 public:
  // Creates dir (and parents) if needed: IoError. keep_last >= 1: ConfigError.
  CheckpointStore(std::string dir, int keep_last);

  // Writes ckpt-<version>.pb atomically, then prunes. Returns the file's path. IoError on
  // failure, in which case the previous checkpoints are untouched.
  std::string Save(const PpoUpdater& updater, const RunConfig& run, const LearnerState& learner = {});
  std::string Save(const Checkpoint& ckpt);

  // The checkpoint files in the folder, highest version first.
  std::vector<std::string> List() const;

  struct Loaded {
    std::string path;
    Checkpoint checkpoint;
  };
  // The newest checkpoint that reads and passes the checks (against expected, if given); each
  // newer file that does not is logged as a warning and, if skipped is given, appended to it as
  // "<file>: <problem>". nullopt when there is none.
  std::optional<Loaded> LoadLatest(const nn::ParamLayout* expected = nullptr,
                                   std::vector<std::string>* skipped = nullptr) const;

  const std::string& dir() const { return dir_; }
  int keep_last() const { return keep_last_; }
  // ckpt-000000000042.pb for version 42.
  static std::string FileName(uint64_t version);

 private:
  void Prune(uint64_t saved_version) const;

  std::string dir_;
  int keep_last_;
};

}  // namespace qs

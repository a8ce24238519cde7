// RolloutStore: records RolloutChunks and EpisodeSummaries to a folder of rollout files
// (docs/storage.md "Rollout files").
//
//   RolloutStore store({dir, 256 << 20, "learner", run_config});
//   store.AddChunk(chunk);      // after the chunk was accepted
//   store.AddEpisode(summary);
//   store.Finish();             // on clean stop: the current file gets its final name
//
// Files are record files (common/io/record_file.h) whose records are RolloutRecords
// (proto/rollout_record.proto): the RunConfig first, then chunks and episodes in the order they
// were added. A file is written as <name>.qsr.tmp and renamed to <name>.qsr when it reaches
// rotate_bytes or on Finish(), so a file under its final name is complete; every record is handed
// to the kernel as soon as it is added, so a crash of the process loses nothing already added
// (an unfinished .tmp reads back up to its last whole record). Names are
// <writer>-<UTC time>-<pid>-<sequence>.qsr, unique per process and created exclusively, so a
// resumed learner or a second recorder never overwrites a file.
//
// With max_bytes (storage.max_gb) the store removes the oldest finished files of its folder at
// each rotation, so that what is left and the next file together stay under the limit; each
// removal is logged and counted in status().
//
// Recording never stops its caller: the first write that fails (disk full, folder missing or
// unwritable) is logged once, kept in status().error, and recording stops for good (the file
// being written stays under its .tmp name, since its last record may be torn). Not thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "proto/config.pb.h"
#include "proto/episode.pb.h"
#include "proto/metrics.pb.h"
#include "proto/rollout.pb.h"

namespace qs {

namespace io {
class RecordWriter;
}

constexpr const char* kRolloutFileSuffix = ".qsr";

struct RolloutStoreOptions {
  std::string dir;                  // created on the first record
  uint64_t rotate_bytes = 256ull << 20;
  std::string writer = "learner";   // first part of every file name
  RunConfig run;                    // the first record of every file
  // Finished files plus the one being written stay under this (0: no limit): at each rotation
  // the oldest finished files of dir are removed until the rest and a whole new file fit.
  uint64_t max_bytes = 0;
};

// A store for the run's storage section (rotate_mb, max_gb) writing to dir as `writer`.
RolloutStoreOptions StoreOptionsFor(const RunConfig& run, const std::string& dir, const std::string& writer);

class RolloutStore {
 public:
  explicit RolloutStore(RolloutStoreOptions options);
  ~RolloutStore();  // leaves an unfinished file as .tmp, as a crash would (call Finish() first)
  RolloutStore(const RolloutStore&) = delete;
  RolloutStore& operator=(const RolloutStore&) = delete;

  // No-ops once recording has stopped.
  void AddChunk(const RolloutChunk& chunk);
  void AddEpisode(const EpisodeSummary& episode);
  // Finishes the current file (if any); the next record begins a new one.
  void Finish();

  bool active() const { return status_.active(); }
  // enabled, active, counts, error and dir, as TrainingMetrics.recording reports them.
  const RecordingStatus& status() const { return status_; }

 private:
  // kind: RolloutRecord field number; bytes: the message serialised.
  void Add(int kind, const google::protobuf::Message& message);
  void Open();
  void Fail(const std::string& error);
  void Prune();  // the oldest finished files, while over max_bytes

  RolloutStoreOptions opt_;
  RecordingStatus status_;
  std::unique_ptr<io::RecordWriter> file_;
  uint64_t bytes_done_ = 0;  // in finished (or abandoned) files
  int sequence_ = 0;
  std::string buffer_;       // one record's data, reused
};

}  // namespace qs

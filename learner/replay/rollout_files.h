// Reading rollout files (written by RolloutStore, rollout_store.h; docs/storage.md).
//
//   for (const std::string& path : ListRolloutFiles({"runs/r1/rollouts"})) {
//     RolloutFileReader file(path);
//     RolloutRecord record;
//     while (file.Next(&record)) { ... record.chunk() ... }
//     for (const auto& p : file.problems()) { ... p.offset, p.reason ... }
//   }
#pragma once

#include <string>
#include <vector>

#include "common/io/record_file.h"
#include "proto/rollout_record.pb.h"

namespace qs {

// Each path is a file (taken as it is) or a folder (its *.qsr and *.qsr.tmp files, not
// recursively, sorted by name, which for one writer is the order they were written in). IoError
// naming the path if it does not exist or a folder holds no rollout file.
std::vector<std::string> ListRolloutFiles(const std::vector<std::string>& paths);

// A file still under its temporary name: its writer was stopped before finishing it (crash,
// disk full) or is still writing it.
bool IsUnfinishedRolloutFile(const std::string& path);

// Reads one rollout file's records in order. Damage is skipped and reported, never thrown
// (RecordReader's checks, plus records that check but do not parse as a RolloutRecord with a
// kind); the constructor throws IoError if the file cannot be opened. Not thread-safe.
class RolloutFileReader {
 public:
  explicit RolloutFileReader(const std::string& path);

  // The next good record; false at the end of the file.
  bool Next(RolloutRecord* record);

  uint64_t record_offset() const { return reader_.record_offset(); }  // of the last returned
  uint64_t file_size() const { return reader_.file_size(); }
  const std::string& path() const { return reader_.path(); }
  bool unfinished() const { return IsUnfinishedRolloutFile(reader_.path()); }
  // Every damaged stretch so far, in file order.
  const std::vector<io::RecordProblem>& problems() const { return problems_; }

 private:
  void TakeReaderProblems();

  io::RecordReader reader_;
  std::vector<io::RecordProblem> problems_;
  size_t reader_problems_seen_ = 0;
  std::string data_;
};

}  // namespace qs

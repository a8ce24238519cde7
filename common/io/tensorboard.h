// TensorBoard event files for scalars, without TensorFlow.
//
// A writer creates <dir>/events.out.tfevents.<unix seconds>.<hostname> (with ".1", ".2", ... on
// a clash: two writers in one folder in the same second), a record file (record_file.h) of
// serialised qs::tb::Event messages (proto/tensorboard.proto, TensorBoard's field numbers). The
// first record is Event{wall_time, file_version: "brain.Event:2"}; then one Event per call.
//
// The file is written in place, not under a temporary name: TensorBoard picks files up by name
// and reads them while they grow. Every call is flushed to the kernel before it returns, so a
// crash of the process loses nothing already added and at most leaves a torn last record, which
// TensorBoard and RecordReader both skip. Close() (or the destructor) also fsyncs.
// Throws IoError naming the file. Not thread-safe: one writer per process and folder.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/io/record_file.h"

namespace qs::io {

class TensorBoardWriter {
 public:
  // Creates dir (and its parents) if needed and opens a new event file in it.
  explicit TensorBoardWriter(const std::string& dir);
  ~TensorBoardWriter();
  TensorBoardWriter(const TensorBoardWriter&) = delete;
  TensorBoardWriter& operator=(const TensorBoardWriter&) = delete;

  // One scalar; wall_time < 0 means now.
  void AddScalar(const std::string& tag, int64_t step, float value, double wall_time = -1);
  // Several scalars of one step in one Event (one record, one flush).
  void AddScalars(int64_t step, const std::vector<std::pair<std::string, float>>& values, double wall_time = -1);
  // SessionLog START at step: TensorBoard discards what this run's files hold for steps >= step
  // from before this event. A learner that resumes from a checkpoint at step s writes this first,
  // so the steps it replays after a crash are not drawn twice.
  void AddSessionStart(int64_t step, double wall_time = -1);

  // fsync and close. Idempotent; later Add* calls throw.
  void Close();

  const std::string& path() const { return writer_->final_path(); }

  static double Now();

 private:
  void Write(const std::string& bytes);

  std::unique_ptr<RecordWriter> writer_;
};

}  // namespace qs::io

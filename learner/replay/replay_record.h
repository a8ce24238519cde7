// qs-replay record: a standalone recorder, just another DDS subscriber of a run (docs/storage.md
// "qs-replay").
#pragma once

#include <cstdint>
#include <string>

#include "common/transport/participant.h"
#include "proto/transport_config.pb.h"
#include "proto/metrics.pb.h"

namespace qs {

struct RecordOptions {
  std::string run;
  std::string out_dir;     // its own folder, never the learner's rollouts/ (one copy per folder)
  int rotate_mb = 0;       // 0: the run's storage.rotate_mb
  double wait_s = 0;       // for the run's config on qs/run; 0: until shutdown
  TransportConfig transport;
};

struct RecordResult {
  RecordingStatus status;
  uint64_t rejected = 0;   // chunks that failed CheckChunk against the run's network
  bool got_config = false;
};

// Waits for the run's RunConfig (qs/run, transient-local: at once while its learner runs), then
// records every chunk that passes CheckChunk and every episode summary of the run, as they
// arrive (no lag filter: it records what actors sent, not what a learner accepted), until
// shutdown is requested; then finishes its file. IoError if wait_s passes without a config.
// A failed write ends it early, with status().error saying why (and the file left unfinished).
RecordResult RecordRollouts(const RecordOptions& options, Participant* participant);

}  // namespace qs

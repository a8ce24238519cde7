// qs-replay publish: re-streams stored chunks onto qs/rollout (docs/storage.md "qs-replay").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/transport/participant.h"
#include "proto/transport_config.pb.h"

namespace qs {

struct PublishOptions {
  std::vector<std::string> files;  // in this order (ListRolloutFiles)
  // The run to publish into: the DDS partition, and every chunk's run_id is set to it (the only
  // field changed) so that the receiving learner's checks apply unchanged.
  std::string run;
  double rate = 0;                 // chunks per second; 0: as fast as the reader takes them
  double wait_s = 60;              // for a matched reader before giving up
  TransportConfig transport;
};

struct PublishResult {
  uint64_t chunks = 0, steps = 0, corrupt_records = 0;
  bool reader_left = false;        // the reader went away before the end (a learner that stopped)
  bool interrupted = false;        // shutdown requested (SIGINT / SIGTERM)
};

// Waits for a reader of qs/rollout in the run (IoError naming the run after wait_s), then writes
// every chunk of every file in order, blocking under back-pressure as an actor does, and waits
// for the reader to acknowledge them. Corrupt records are skipped (counted, and logged with
// their offsets). Returns early when the reader leaves or shutdown is requested.
PublishResult PublishRollouts(const PublishOptions& options, Participant* participant);

}  // namespace qs

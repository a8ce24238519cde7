// The learner's checks of its side topics qs/episode and qs/status (docs/design.md §3 "Bad input").
//
// Episode summaries feed the metrics' episode statistics and heartbeats feed actors_alive, so a
// summary or heartbeat of another run, or a summary with NaN in it, would corrupt what operators
// read. Each one refused is counted in TrainingMetrics.rejected (proto/metrics.proto), beside the
// payloads the transport readers could not parse. Not thread-safe: the learner's loop owns it.
#pragma once

#include <cstdint>
#include <string>

#include "common/transport/envelope_endpoint.h"
#include "proto/episode.pb.h"
#include "proto/metrics.pb.h"
#include "proto/status.pb.h"

namespace qs {

class SideInputFilter {
 public:
  explicit SideInputFilter(std::string run_id) : run_id_(std::move(run_id)) {}

  // True if the summary may be used; otherwise it is counted.
  bool Episode(const EpisodeSummary& s);
  // True if the heartbeat may be used; otherwise it is counted.
  bool Status(const Heartbeat& h);

  // Writes every count, those of the readers (empty or unparsable payloads) included, to *out.
  void Fill(const ReaderCounters& episode_reader, const ReaderCounters& status_reader, RejectedInput* out) const;

 private:
  std::string run_id_;
  uint64_t episode_wrong_run_ = 0, episode_bad_value_ = 0, status_wrong_run_ = 0;
};

}  // namespace qs

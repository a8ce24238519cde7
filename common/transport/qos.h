// QoS profiles of the quadsearch topics, set explicitly on both ends (Cyclone's reader defaults
// are best-effort keep-last 1, which would lose chunks silently: docs/design.md §5).
//
// One profile serves a topic's writers and readers alike: each side uses the policies that apply
// to it (history and resource limits bound a reader's cache and a writer's queue of
// unacknowledged samples; max_blocking_time only matters to a writer).
//
//   RolloutQos      reliable, keep-all, volatile; resource limits rollout_queue_depth samples.
//                   A reader holds at most that many chunks; when it is full it refuses (does not
//                   acknowledge) further ones, the writer's queue fills and Write blocks:
//                   back-pressure, never silent loss.
//   LatestValueQos  reliable, transient-local, keep-last 1 (per source): a reader that joins late
//                   gets the latest RunConfig / PolicyWeights at once.
//   StreamQos       reliable, volatile, keep-last history_depth: metrics and episode summaries.
//   StatusQos       StreamQos plus automatic liveliness with lease liveliness_lease_s, so a
//                   reader notices a dead process (Reader::alive_writers).
//
// Thread-safety: the functions are pure; a Qos object is not shared between threads.
#pragma once

#include <dds/dds.h>

#include <memory>
#include <string>

#include "common/transport/topics.h"
#include "proto/transport_config.pb.h"

namespace qs {

struct QosDeleter {
  void operator()(dds_qos_t* qos) const { dds_delete_qos(qos); }
};
using Qos = std::unique_ptr<dds_qos_t, QosDeleter>;

// A fresh, empty QoS object (TransportError if Cyclone cannot allocate one).
Qos NewQos();

Qos RolloutQos(const TransportConfig& cfg);
Qos LatestValueQos(const TransportConfig& cfg);
Qos StreamQos(const TransportConfig& cfg);
Qos StatusQos(const TransportConfig& cfg);

// The profile of a topic: kRollout -> RolloutQos, kRun and kWeights -> LatestValueQos,
// kMetrics and kEpisode -> StreamQos, kStatus -> StatusQos.
Qos ChannelQos(Channel channel, const TransportConfig& cfg);

// Publisher / subscriber QoS: the one partition a run's traffic lives in (the run id).
Qos PartitionQos(const std::string& run_id);

}  // namespace qs

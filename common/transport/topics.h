// The quadsearch topics (docs/design.md §1, docs/transport.md): one Cyclone DDS topic per kind of
// message, every one of type qs::Envelope (proto/envelope.idl) carrying a serialised protobuf. A
// Topic<Msg> binds the name to the message type, so Writer<Msg> / Reader<Msg> cannot be opened on
// the wrong topic.
//
//   topic        message           QoS (qos.h)                             writers
//   qs/run       RunConfig         reliable, transient-local, keep-last 1  learner
//   qs/rollout   RolloutChunk      reliable, keep-all, resource limits     actors
//   qs/weights   PolicyWeights     reliable, transient-local, keep-last 1  learner
//   qs/metrics   TrainingMetrics   reliable, keep-last N                   learner
//   qs/episode   EpisodeSummary    reliable, keep-last N                   actors
//   qs/status    Heartbeat         reliable, keep-last N, liveliness       everyone
#pragma once

#include "proto/config.pb.h"
#include "proto/episode.pb.h"
#include "proto/metrics.pb.h"
#include "proto/rollout.pb.h"
#include "proto/status.pb.h"
#include "proto/weights.pb.h"

namespace qs {

enum class Channel { kRun, kRollout, kWeights, kMetrics, kEpisode, kStatus };
inline constexpr int kNumChannels = 6;

// "qs/run", "qs/rollout", ...
const char* TopicName(Channel channel);

template <typename Msg>
struct Topic {
  Channel channel;
  const char* name() const { return TopicName(channel); }
};

inline constexpr Topic<RunConfig> kRunTopic{Channel::kRun};
inline constexpr Topic<RolloutChunk> kRolloutTopic{Channel::kRollout};
inline constexpr Topic<PolicyWeights> kWeightsTopic{Channel::kWeights};
inline constexpr Topic<TrainingMetrics> kMetricsTopic{Channel::kMetrics};
inline constexpr Topic<EpisodeSummary> kEpisodeTopic{Channel::kEpisode};
inline constexpr Topic<Heartbeat> kStatusTopic{Channel::kStatus};

}  // namespace qs

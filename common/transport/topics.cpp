#include "common/transport/topics.h"

namespace qs {

const char* TopicName(Channel channel) {
  switch (channel) {
    case Channel::kRun: return "qs/run";
    case Channel::kRollout: return "qs/rollout";
    case Channel::kWeights: return "qs/weights";
    case Channel::kMetrics: return "qs/metrics";
    case Channel::kEpisode: return "qs/episode";
    case Channel::kStatus: return "qs/status";
  }
  return "qs/unknown";
}

}  // namespace qs

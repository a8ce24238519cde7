// What an actor publishes for one collected batch (RolloutCollector): one RolloutChunk per env,
// named by (run, actor, env, chunk index), with the policy version that acted and the episode id
// of each of its steps, and one EpisodeSummary per episode that ended in the batch, named by the
// same episode id, so that a stored chunk and its episode's summary can be joined (qs-replay).
// Episode ids count per env from 0; chunk indices per env from 0 (gaps tell the learner of lost
// chunks). Not thread-safe: the actor's loop owns it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "actor/service/rollout_collector.h"
#include "common/rollout/obs_codec.h"
#include "common/rollout/rollout_batch.h"
#include "proto/episode.pb.h"
#include "proto/rollout.pb.h"

namespace qs {

class RolloutMessages {
 public:
  // encoding: how the chunks' observations are encoded (the run's transport.obs_codec).
  RolloutMessages(std::string run_id, uint32_t actor_id, int envs, const ObsEncoding& encoding);

  // batch: envs rows of one chunk each (steps == seq_len); finished: the episodes that ended in
  // it, in the order the collector reports them. Fills chunks (one per env) and summaries (one
  // per finished episode) and advances the chunk indices and episode ids.
  void Build(const RolloutBatch& batch, const std::vector<FinishedEpisode>& finished, uint64_t version,
             std::vector<RolloutChunk>* chunks, std::vector<EpisodeSummary>* summaries);

 private:
  std::string run_id_;
  uint32_t actor_id_;
  ObsEncoding encoding_;
  std::vector<uint64_t> chunk_index_, episode_id_;  // [envs]: the next chunk's, the current episode's
};

}  // namespace qs

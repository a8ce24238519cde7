#include "actor/service/rollout_messages.h"

#include <deque>
#include <utility>

#include "common/rollout/rollout_chunk.h"

namespace qs {

RolloutMessages::RolloutMessages(std::string run_id, uint32_t actor_id, int envs, const ObsEncoding& encoding)
    : run_id_(std::move(run_id)), actor_id_(actor_id), encoding_(encoding), chunk_index_(envs, 0), episode_id_(envs, 0) {}

void RolloutMessages::Build(const RolloutBatch& batch, const std::vector<FinishedEpisode>& finished, uint64_t version,
                            std::vector<RolloutChunk>* chunks, std::vector<EpisodeSummary>* summaries) {
  const int64_t envs = static_cast<int64_t>(chunk_index_.size()), L = batch.steps;
  chunks->resize(static_cast<size_t>(envs));
  // Ids of the episodes that ended in this batch, per env in the order they ended (the order of
  // `finished`), so that each EpisodeSummary names its episode as the chunks do.
  std::vector<std::deque<uint64_t>> ended(static_cast<size_t>(envs));
  for (int64_t e = 0; e < envs; ++e) {
    RolloutChunk& chunk = (*chunks)[e];
    ChunkFromBatchRow(batch, e, encoding_, &chunk);
    chunk.set_run_id(run_id_);
    chunk.set_actor_id(actor_id_);
    chunk.set_env_id(static_cast<uint32_t>(e));
    chunk.set_chunk_index(chunk_index_[e]++);
    chunk.set_policy_version(version);
    for (int64_t t = 0; t < L; ++t) {
      const int64_t r = batch.row(e, t);
      if (t > 0 && batch.episode_start[r]) ++episode_id_[e];
      chunk.add_episode_ids(episode_id_[e]);
      if (batch.terminated[r] || batch.truncated[r]) ended[e].push_back(episode_id_[e]);
    }
    if (batch.terminated[batch.row(e, L - 1)] || batch.truncated[batch.row(e, L - 1)]) ++episode_id_[e];
  }
  summaries->clear();
  for (const FinishedEpisode& rec : finished) {
    EpisodeSummary& s = summaries->emplace_back();
    s.set_run_id(run_id_);
    s.set_actor_id(actor_id_);
    s.set_env_id(rec.env);
    if (!ended[rec.env].empty()) {
      s.set_episode_id(ended[rec.env].front());
      ended[rec.env].pop_front();
    }
    s.set_seed(rec.seed);
    s.set_policy_version(version);
    s.set_steps(rec.steps);
    s.set_episode_return(static_cast<float>(rec.episode_return));
    s.set_success(rec.success);
    s.set_success_step(rec.success_step);
    s.set_final_entropy(static_cast<float>(rec.final_entropy));
    s.set_invalid_actions(rec.invalid_actions);
    for (const Pose& p : rec.poses) {
      PoseSample* ps = s.add_poses();
      ps->set_x(p.position.x());
      ps->set_y(p.position.y());
      ps->set_z(p.position.z());
      ps->set_yaw(p.yaw);
    }
  }
}

}  // namespace qs

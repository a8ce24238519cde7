// RolloutMessages, in one process: the chunks and episode summaries an actor publishes for the
// batches a real collector fills (SearchEnvs of 12-step episodes, chunks of 8 steps).
#include "actor/service/rollout_messages.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "actor/env/batched_env.h"
#include "actor/service/rollout_collector.h"
#include "common/config/scenario.h"
#include "common/rollout/rollout_chunk.h"
#include "proto/config.pb.h"
#include "tests/reference/reference_config.h"

namespace qs {
namespace {

TEST(RolloutMessagesTest, ChunksAndSummariesNameTheSameEpisodes) {
  EnvConfig env_cfg;
  env_cfg.set_max_steps(12);
  BatchedEnv envs(ScenarioPreset("multi-room"), env_cfg, 3, 500, 0);
  nn::PolicyNet net(testing::ReferenceConfig());
  RolloutCollector collector(&envs, &net, 7);
  RolloutBatch batch;
  batch.Allocate(3, 8, 8, 84, 9, net.config().state_size());
  RolloutMessages messages("run-m", 4, 3, ObsEncoding{OBS_ZSTD, 1});
  std::vector<FinishedEpisode> finished;
  std::vector<RolloutChunk> chunks;
  std::vector<EpisodeSummary> summaries;
  const ChunkShape shape{"run-m", 8, 84, 9, net.config().state_size(), 6};
  std::vector<std::vector<uint64_t>> step_episode(3);  // env -> the episode id of each step
  std::vector<EpisodeSummary> all_summaries;
  for (uint64_t k = 0; k < 3; ++k) {  // 24 steps: episodes end after steps 11 and 23
    finished.clear();
    collector.Collect(&batch, &finished);
    messages.Build(batch, finished, /*version=*/10 + k, &chunks, &summaries);
    ASSERT_EQ(chunks.size(), 3u);
    for (uint32_t e = 0; e < 3; ++e) {
      const RolloutChunk& c = chunks[e];
      std::string detail;
      EXPECT_EQ(CheckChunk(c, shape, &detail), ChunkProblem::kNone) << detail;
      EXPECT_EQ(c.run_id(), "run-m");
      EXPECT_EQ(c.actor_id(), 4u);
      EXPECT_EQ(c.env_id(), e);
      EXPECT_EQ(c.chunk_index(), k);
      EXPECT_EQ(c.policy_version(), 10 + k);
      ASSERT_EQ(c.episode_ids_size(), 8);
      for (uint64_t id : c.episode_ids()) step_episode[e].push_back(id);
    }
    all_summaries.insert(all_summaries.end(), summaries.begin(), summaries.end());
  }
  // Steps 0..11 are episode 0, 12..23 episode 1, in every env.
  for (int e = 0; e < 3; ++e) {
    for (int t = 0; t < 24; ++t) EXPECT_EQ(step_episode[e][t], static_cast<uint64_t>(t / 12)) << e << "," << t;
  }
  // One summary per ended episode, named as its steps are, with the version that acted last.
  ASSERT_EQ(all_summaries.size(), 6u);
  for (const EpisodeSummary& s : all_summaries) {
    EXPECT_EQ(s.run_id(), "run-m");
    EXPECT_EQ(s.actor_id(), 4u);
    EXPECT_EQ(s.steps(), 12);
    EXPECT_EQ(s.poses_size(), 13);
    EXPECT_EQ(s.policy_version(), s.episode_id() == 0 ? 11u : 12u);
    EXPECT_TRUE(s.seed() == 500u + s.env_id() || s.seed() == 503u + s.env_id()) << s.seed();
  }
}

// An ablated run (no depth image): the envs skip it, the chunks carry the two maps alone
// (obs_channels 2), the learner's shape for that run accepts them, and the full network's shape
// refuses them as bad_shape.
TEST(RolloutMessagesTest, AnAblatedRunsChunksCarryOnlyTheImagesItsNetworkReads) {
  RunConfig run;
  run.set_run_id("run-a");
  run.mutable_ppo()->set_seq_len(8);
  run.mutable_network()->set_use_depth(false);
  nn::PolicyNetConfig net_cfg = testing::ReferenceConfig();
  net_cfg.inputs = ObservationInputs::From(run.network());
  nn::PolicyNet net(net_cfg);
  EnvConfig env_cfg;
  env_cfg.set_max_steps(12);
  BatchedEnv envs(ScenarioPreset("multi-room"), env_cfg, 2, 500, 0, net_cfg.inputs);
  RolloutCollector collector(&envs, &net, 7);  // resets the envs
  const Observation first = envs.env(0).observation();
  EXPECT_EQ(first.depth, std::vector<uint8_t>(84 * 84, 0));  // not computed
  RolloutBatch batch;
  batch.Allocate(2, 8, 8, 84, 9, net_cfg.state_size(), net_cfg.inputs.channels());
  std::vector<FinishedEpisode> finished;
  collector.Collect(&batch, &finished);
  RolloutMessages messages("run-a", 1, 2, ObsEncoding{});
  std::vector<RolloutChunk> chunks;
  std::vector<EpisodeSummary> summaries;
  messages.Build(batch, finished, 1, &chunks, &summaries);
  ASSERT_EQ(chunks.size(), 2u);
  ChunkShape ablated = ChunkShapeOf(run);
  ablated.hidden = net_cfg.state_size();  // the reduced network's width, not the thesis's
  EXPECT_EQ(ablated.channels, 2);
  ChunkShape full = ablated;
  full.channels = 3;
  for (const RolloutChunk& c : chunks) {
    EXPECT_EQ(c.obs_channels(), 2);
    EXPECT_EQ(c.observations().size(), 8u * 2 * 84 * 84);
    std::string detail;
    EXPECT_EQ(CheckChunk(c, ablated, &detail), ChunkProblem::kNone) << detail;
    EXPECT_EQ(CheckChunk(c, full, &detail), ChunkProblem::kBadShape);
    EXPECT_NE(detail.find("obs_channels 2"), std::string::npos) << detail;
  }
  // Step 0's planes are env 0's first local and global maps, in that order.
  const uint8_t* step0 = batch.obs_at(0, 0);
  EXPECT_TRUE(std::equal(first.local_map.begin(), first.local_map.end(), step0));
  EXPECT_TRUE(std::equal(first.global_map.begin(), first.global_map.end(), step0 + 84 * 84));
  EXPECT_NE(first.global_map, std::vector<uint8_t>(84 * 84, 0));
}

}  // namespace
}  // namespace qs

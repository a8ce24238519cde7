#include "actor/service/rollout_collector.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/config/scenario.h"
#include "learner/ppo/gae.h"
#include "learner/ppo/minibatch.h"
#include "tests/reference/reference_config.h"

namespace qs {
namespace {

struct Fixture {
  EnvConfig env_cfg;
  std::unique_ptr<BatchedEnv> envs;
  std::unique_ptr<nn::PolicyNet> net;
  RolloutBatch batch;
  explicit Fixture(int max_steps) {
    env_cfg.set_max_steps(max_steps);
    envs = std::make_unique<BatchedEnv>(ScenarioPreset("multi-room"), env_cfg, 3, 500, 1);
    net = std::make_unique<nn::PolicyNet>(testing::ReferenceConfig());  // narrow: fast, same code paths
    batch.Allocate(3, 32, 8, 84, 9, 16);
  }
};

TEST(RolloutCollectorTest, FillsAWellFormedBatchAndReportsEpisodes) {
  Fixture f(/*max_steps=*/12);
  RolloutCollector collector(f.envs.get(), f.net.get(), 7);
  std::vector<FinishedEpisode> episodes;
  collector.Collect(&f.batch, &episodes);
  std::string problem;
  EXPECT_EQ(CheckRolloutBatch(f.batch, 6, &problem), BatchProblem::kNone) << problem;
  // 32 steps with 12-step episodes: every env ends episodes after steps 11 and 23.
  ASSERT_EQ(episodes.size(), 6u);
  for (int e = 0; e < 3; ++e) {
    EXPECT_EQ(f.batch.episode_start[f.batch.row(e, 0)], 1);
    for (int t = 0; t < 32; ++t) {
      const int64_t r = f.batch.row(e, t);
      const bool ends = (t % 12) == 11;
      EXPECT_EQ(f.batch.truncated[r], ends) << e << "," << t;
      EXPECT_EQ(f.batch.terminated[r], 0);
      if (t > 0) EXPECT_EQ(f.batch.episode_start[r], (t - 1) % 12 == 11) << e << "," << t;
      if (ends) EXPECT_NE(f.batch.truncation_value[r], 0.0f);
      // The recorded action vector is the observation's: the start token exactly at episode starts.
      EXPECT_EQ(f.batch.action_vec[r * 9 + kStartToken], f.batch.episode_start[r] ? 1.0f : 0.0f);
    }
  }
  // Episode seeds: env e plays base + e, then base + e + 3.
  int first_episodes = 0;
  for (const auto& ep : episodes) {
    EXPECT_EQ(ep.steps, 12);
    EXPECT_EQ(ep.poses.size(), 13u);  // start + one per step
    EXPECT_TRUE(ep.seed == 500u + ep.env || ep.seed == 503u + ep.env) << ep.seed;
    first_episodes += ep.seed == 500u + ep.env;
    EXPECT_GT(ep.final_entropy, 0.0);
    EXPECT_LT(ep.final_entropy, 1.0);
  }
  EXPECT_EQ(first_episodes, 3);
}

TEST(RolloutCollectorTest, LearnerReplayReproducesTheActorsLogProbabilities) {
  // The learner replays each sequence from its stored state with Evaluate; that must give the
  // log-probabilities and values the collector recorded from Act, or PPO's ratio is wrong.
  Fixture f(/*max_steps=*/10);
  RolloutCollector collector(f.envs.get(), f.net.get(), 3);
  std::vector<FinishedEpisode> episodes;
  collector.Collect(&f.batch, &episodes);  // a second call continues across the batch boundary
  collector.Collect(&f.batch, &episodes);
  const Advantages adv = ComputeGae(f.batch, 0.99, 0.95);
  Minibatch mb;
  std::vector<int64_t> all(f.batch.num_sequences());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int64_t>(i);
  GatherMinibatch(f.batch, adv, all, &mb);
  nn::PolicyNet::SequenceInput in;
  in.obs = nn::PackedObs(mb.obs.data(), mb.action_vec.data(), 84);
  in.episode_start = mb.episode_start.data();
  in.h0 = mb.h0.data();
  in.c0 = mb.c0.data();
  in.steps = mb.steps;
  in.batch = mb.batch;
  f.net->Evaluate(in);
  const float* logits = f.net->logits();
  const float* values = f.net->values();
  double worst = 0;
  for (int64_t i = 0; i < mb.samples(); ++i) {
    double mx = -1e30, sum = 0;
    for (int a = 0; a < 6; ++a) mx = std::max(mx, static_cast<double>(logits[i * 6 + a]));
    for (int a = 0; a < 6; ++a) sum += std::exp(logits[i * 6 + a] - mx);
    const double logp = logits[i * 6 + mb.actions[i]] - mx - std::log(sum);
    worst = std::max(worst, std::abs(logp - mb.old_logp[i]));
    worst = std::max(worst, std::abs(static_cast<double>(values[i]) - mb.old_values[i]));
  }
  EXPECT_LT(worst, 1e-4);
}

}  // namespace
}  // namespace qs

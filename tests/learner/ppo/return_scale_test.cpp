// ReturnScale (ppo.normalize_reward): the discounted returns it measures, worked out by hand
// (gamma = 0.5 keeps the arithmetic exact), the merge of batches, the scale GAE then applies,
// and the updater's use of it, including the rollback of a skipped update. (A checkpoint's
// statistics are checked by CheckCheckpoint: checkpoint_store_test.)
#include "learner/ppo/return_scale.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "learner/ppo/gae.h"
#include "learner/ppo/ppo_updater.h"

namespace qs {
namespace {

// Population mean and variance, as the statistics should hold them.
void MeanVar(const std::vector<double>& g, double* mean, double* var) {
  *mean = 0;
  for (double x : g) *mean += x;
  *mean /= g.size();
  *var = 0;
  for (double x : g) *var += (x - *mean) * (x - *mean);
  *var /= g.size();
}

// Env 0: rewards 1, 1, 1, 1, terminated at t = 1, truncated at t = 3 with V(final obs) = 4.
// Env 1: rewards 0, 0, 0, 2, no end: bootstrap V = 8.
RolloutBatch HandBatch() {
  RolloutBatch b;
  b.Allocate(2, 4, 2, 36, 9, 4);
  b.rewards = {1, 1, 1, 1, /* env 1 */ 0, 0, 0, 2};
  b.terminated[1] = 1;
  b.truncated[3] = 1;
  b.truncation_value[3] = 4;
  b.bootstrap_value = {99, 8};  // env 0's last step ended its episode: 99 must not be used
  return b;
}

TEST(ReturnScaleTest, DiscountedReturnsToGoByHand) {
  ReturnScale rs;
  EXPECT_EQ(rs.scale(), 1.0f) << "no statistics yet: rewards as they are";
  rs.Observe(HandBatch(), 0.5);
  // Env 0: G_3 = 1 + 0.5·4 = 3, G_2 = 1 + 0.5·3 = 2.5, G_1 = 1 (terminated), G_0 = 1 + 0.5 = 1.5.
  // Env 1: G_3 = 2 + 0.5·8 = 6, then 3, 1.5, 0.75.
  double mean, var;
  MeanVar({1.5, 1, 2.5, 3, 0.75, 1.5, 3, 6}, &mean, &var);
  EXPECT_EQ(rs.count(), 8);
  EXPECT_NEAR(rs.mean(), mean, 1e-12);
  EXPECT_NEAR(rs.variance(), var, 1e-12);
  EXPECT_NEAR(rs.scale(), 1.0 / std::sqrt(var + 1e-8), 1e-6);
}

TEST(ReturnScaleTest, BootstrapValuesAreInTheScaledUnitsOfTheCritic) {
  ReturnScale rs;
  rs.Observe(HandBatch(), 0.5);
  const double s = rs.scale();
  const ReturnStats before = rs.ToProto();
  // A second batch: env 1's bootstrap value 8 is the critic's, in scaled units: raw 8 / s.
  RolloutBatch b = HandBatch();
  rs.Observe(b, 0.5);
  const double g3 = 2 + 0.5 * 8 / s, g2 = 0.5 * g3, g1 = 0.5 * g2, g0 = 0.5 * g1;
  const double t3 = 1 + 0.5 * 4 / s, t2 = 1 + 0.5 * t3;  // the truncation's value too
  double mean, var;
  MeanVar({1.5, 1, 2.5, 3, 0.75, 1.5, 3, 6, 1.5, 1, t2, t3, g0, g1, g2, g3}, &mean, &var);
  EXPECT_EQ(rs.count(), 16);
  EXPECT_NEAR(rs.mean(), mean, 1e-9) << "merged as if one batch";
  EXPECT_NEAR(rs.variance(), var, 1e-9);
  // Restored from a checkpoint's statistics, it goes on exactly as the original.
  ReturnScale restored;
  restored.FromProto(before);
  restored.Observe(b, 0.5);
  EXPECT_EQ(restored.mean(), rs.mean());
  EXPECT_EQ(restored.variance(), rs.variance());
}

TEST(ReturnScaleTest, GaeMultipliesTheRewardsByTheScale) {
  RolloutBatch b = HandBatch();
  b.values = {1, 2, 3, 4, 0, 0, 0, 0};
  const Advantages one = ComputeGae(b, 0.5, 0.5);
  // Scaling rewards by 2 with values 0 doubles every advantage: use env 1 (values 0, bootstrap 8 -> 0).
  b.bootstrap_value[1] = 0;
  const Advantages a1 = ComputeGae(b, 0.5, 0.5, 1.0), a2 = ComputeGae(b, 0.5, 0.5, 2.0);
  for (int t = 4; t < 8; ++t) EXPECT_FLOAT_EQ(a2.advantages[t], 2 * a1.advantages[t]) << "t " << t;
  // Env 0 by hand with scale 2: t = 1 terminated, δ = 2 - 2 = 0; t = 0: δ = 2 + 0.5·2 - 1 = 2, A = 2.
  EXPECT_FLOAT_EQ(a2.advantages[1], 0.0f);
  EXPECT_FLOAT_EQ(a2.advantages[0], 2.0f);
  EXPECT_FLOAT_EQ(one.advantages[0], 0.75f);  // the unscaled answer of gae_test
}

nn::PolicyNetConfig TinyNet() {
  nn::PolicyNetConfig c;
  c.image_size = 36;
  c.conv1_channels = 2;
  c.conv2_channels = 2;
  c.conv3_channels = 2;
  c.encoder_features = 4;
  c.action_features = 8;
  c.lstm_hidden = 4;
  c.head_hidden = 4;
  return c;
}

TEST(ReturnScaleTest, TheUpdaterScalesWithTheStatisticsIncludingThisBatchAndRollsThemBack) {
  nn::PolicyNet net(TinyNet());
  PpoConfig cfg;
  cfg.set_n_envs(2);
  cfg.set_n_steps(4);
  cfg.set_seq_len(2);
  cfg.set_minibatch_size(8);
  cfg.set_normalize_reward(true);
  cfg.set_gamma(0.5);
  PpoUpdater up(cfg, &net);
  RolloutBatch b = HandBatch();
  const UpdateStats s = up.Update(b);
  ASSERT_FALSE(s.skipped) << s.skip_reason;
  ReturnScale expected;
  expected.Observe(b, 0.5);
  EXPECT_EQ(up.return_scale().count(), 8);
  EXPECT_FLOAT_EQ(static_cast<float>(s.reward_scale), expected.scale());
  EXPECT_NE(s.reward_scale, 1.0);
  // The statistics behind the scale come with the update's figures (each metrics line logs them).
  ASSERT_TRUE(s.return_stats.has_value());
  EXPECT_EQ(s.return_stats->count(), 8);
  EXPECT_EQ(s.return_stats->m2(), up.return_scale().ToProto().m2());
  // A batch with a NaN reward is refused before it touches the statistics.
  const ReturnStats kept = up.return_scale().ToProto();
  b.rewards[2] = std::numeric_limits<float>::quiet_NaN();
  const UpdateStats skipped = up.Update(b);
  EXPECT_TRUE(skipped.skipped);
  ASSERT_TRUE(skipped.return_stats.has_value());  // what the metrics line logs: the statistics kept
  EXPECT_EQ(skipped.return_stats->count(), kept.count());
  EXPECT_EQ(up.return_scale().count(), kept.count());
  EXPECT_EQ(up.return_scale().mean(), kept.mean());
  // Off (the thesis's setting): the scale stays 1 and nothing is measured.
  nn::PolicyNet net2(TinyNet());
  cfg.set_normalize_reward(false);
  PpoUpdater plain(cfg, &net2);
  const UpdateStats ps = plain.Update(HandBatch());
  EXPECT_EQ(ps.reward_scale, 1.0);
  EXPECT_FALSE(ps.return_stats.has_value());
  EXPECT_EQ(plain.return_scale().count(), 0);
}

}  // namespace
}  // namespace qs

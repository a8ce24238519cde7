// PpoUpdater: the learner reproduces the actor's policy, counters and schedule, and a non-finite
// update is skipped with the weights it started from.
#include "learner/ppo/ppo_updater.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "actor/env/batched_env.h"
#include "actor/service/rollout_collector.h"
#include "tests/learner/cue_memory_env.h"

namespace qs {
namespace {

nn::PolicyNetConfig ToyNet() {
  nn::PolicyNetConfig c;
  c.image_size = 36;
  c.conv1_channels = 2;
  c.conv2_channels = 2;
  c.conv3_channels = 2;
  c.encoder_features = 4;
  c.action_features = 16;
  c.lstm_hidden = 16;
  c.head_hidden = 16;
  return c;
}

PpoConfig ToyPpo(int envs, int steps, int seq_len, int minibatch) {
  PpoConfig p;
  p.set_n_envs(envs);
  p.set_n_steps(steps);
  p.set_seq_len(seq_len);
  p.set_minibatch_size(minibatch);
  return p;
}

// 8 memory-task envs through the production collector.
struct Fixture {
  nn::PolicyNet net{ToyNet()};
  BatchedEnv env{[] { return std::make_unique<testing::CueMemoryEnv>(4, 36); }, 8, 1, 0};
  RolloutCollector collector{&env, &net, 2};
  RolloutBatch batch;
  std::vector<FinishedEpisode> finished;
  explicit Fixture(int steps = 16, int seq_len = 8) { batch.Allocate(8, steps, seq_len, 36, 9, 16); }
  void Collect() { collector.Collect(&batch, &finished); }
};

TEST(PpoUpdaterTest, LearnerReplaysTheActorsPolicyExactly) {
  Fixture f;
  f.Collect();
  f.Collect();  // the second batch starts mid-episode with carried LSTM state
  PpoConfig cfg = ToyPpo(8, 16, 8, 8 * 16);  // one minibatch = the whole batch, one epoch
  cfg.set_n_epochs(1);
  PpoUpdater up(cfg, &f.net);
  const UpdateStats s = up.Update(f.batch);
  ASSERT_FALSE(s.skipped) << s.skip_reason;
  EXPECT_EQ(s.minibatches, 1);
  // The loss is computed before the step: every ratio must be 1.
  EXPECT_LT(s.approx_kl, 1e-8);
  EXPECT_EQ(s.clip_fraction, 0.0);
  EXPECT_EQ(s.version, 1u);
  EXPECT_EQ(s.env_steps, 128);
  EXPECT_GT(s.grad_norm, 0.0);
  EXPECT_GT(s.samples_per_s, 0.0);
  EXPECT_NEAR(s.entropy, std::log(6.0), 0.01);  // the policy output starts near uniform (gain 0.01)
}

TEST(PpoUpdaterTest, CountsVersionsStepsAndDropsTheLearningRate) {
  Fixture f;
  PpoConfig cfg = ToyPpo(8, 16, 8, 64);
  cfg.set_lr_drop_steps(200);
  PpoUpdater up(cfg, &f.net);
  f.Collect();
  UpdateStats a = up.Update(f.batch);
  f.Collect();
  UpdateStats b = up.Update(f.batch);
  UpdateStats c = up.Update(f.batch);
  EXPECT_FLOAT_EQ(static_cast<float>(a.learning_rate), 2.5e-4f);
  EXPECT_FLOAT_EQ(static_cast<float>(b.learning_rate), 2.5e-4f);  // starts at 128 < 200
  EXPECT_FLOAT_EQ(static_cast<float>(c.learning_rate), 1.0e-4f);  // starts at 256
  EXPECT_EQ(c.version, 3u);
  EXPECT_EQ(c.env_steps, 384);
  EXPECT_EQ(a.minibatches, 4);  // 2 epochs x 128 / 64
  EXPECT_EQ(a.samples, 256);
}

TEST(PpoUpdaterTest, NonFiniteBatchIsSkippedAndReported) {
  Fixture f;
  f.Collect();
  f.batch.rewards[5] = std::nanf("");
  PpoUpdater up(ToyPpo(8, 16, 8, 64), &f.net);
  const std::vector<float> before(f.net.params(), f.net.params() + f.net.num_params());
  const UpdateStats s = up.Update(f.batch);
  EXPECT_TRUE(s.skipped);
  EXPECT_NE(s.skip_reason.find("rewards[5] is not finite"), std::string::npos) << s.skip_reason;
  EXPECT_EQ(s.version, 0u);
  EXPECT_TRUE(std::equal(before.begin(), before.end(), f.net.params()));
}

TEST(PpoUpdaterTest, UpdateThatDivergesMidwayRestoresTheWeightsItStartedFrom) {
  Fixture f;
  f.Collect();
  const PpoConfig cfg = ToyPpo(8, 16, 8, 64);
  PpoUpdater good(cfg, &f.net);
  ASSERT_FALSE(good.Update(f.batch).skipped);  // one good update: Adam has state to restore
  const std::vector<float> before(f.net.params(), f.net.params() + f.net.num_params());
  // An absurd but finite behaviour log-probability makes the ratio overflow to Inf in whichever
  // minibatch holds that sample. Put it in a sequence that comes after the first minibatch, so
  // that at least one Adam step has been applied when the update is abandoned.
  bool found = false;
  for (int64_t seq = 0; seq < f.batch.num_sequences() && !found; ++seq) {
    RolloutBatch corrupt = f.batch;
    const int64_t e = seq / corrupt.sequences_per_env(), t = (seq % corrupt.sequences_per_env()) * corrupt.seq_len;
    corrupt.logp[corrupt.row(e, t + 3)] = -1e30f;
    PpoUpdater up(cfg, &f.net);  // same seed each time: the same shuffle
    const UpdateStats s = up.Update(corrupt);
    ASSERT_TRUE(s.skipped) << "sequence " << seq;
    EXPECT_NE(s.skip_reason.find("non-finite loss"), std::string::npos) << s.skip_reason;
    EXPECT_TRUE(std::equal(before.begin(), before.end(), f.net.params())) << "weights not restored";
    EXPECT_EQ(up.version(), 0u);
    EXPECT_EQ(up.optimizer().step(), 0);
    EXPECT_TRUE(std::all_of(up.optimizer().m().begin(), up.optimizer().m().end(), [](float v) { return v == 0; }));
    found = s.minibatches >= 1;
  }
  EXPECT_TRUE(found) << "no sequence landed after the first minibatch";
}

TEST(PpoUpdaterTest, MalformedBatchShapeIsSkipped) {
  Fixture f(16, 4);  // batch stored states every 4 steps, the updater expects 8
  f.Collect();
  PpoUpdater up(ToyPpo(8, 16, 8, 64), &f.net);
  const UpdateStats s = up.Update(f.batch);
  EXPECT_TRUE(s.skipped);
  EXPECT_NE(s.skip_reason.find("seq_len"), std::string::npos) << s.skip_reason;
}

}  // namespace
}  // namespace qs

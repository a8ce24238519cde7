// PPO + LSTM learns a task that needs memory (CueMemoryEnv: the cue is visible only on the first
// of 4 steps and decides the rewarded action on the last), within a bounded number of updates;
// the same network with its state zeroed before every step (a feed-forward policy) cannot get
// past the 0.5 a memoryless policy is limited to. Experience comes from the production
// RolloutCollector over a BatchedEnv of CueMemoryEnvs, as in training.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "actor/env/batched_env.h"
#include "actor/service/rollout_collector.h"
#include "learner/ppo/ppo_updater.h"
#include "tests/learner/cue_memory_env.h"

namespace qs {
namespace {

struct Result {
  int updates_to_solve = -1;  // first update after which the last batch's mean reward >= 0.9
  double final_mean = 0;      // mean episode reward of the last batch
};

Result Train(bool feed_forward, int max_updates, nn::Precision precision = nn::Precision::kFp32) {
  nn::PolicyNetConfig nc;
  nc.precision = precision;
  nc.image_size = 36;  // blank images: the smallest the three convolutions accept
  nc.conv1_channels = 2;
  nc.conv2_channels = 2;
  nc.conv3_channels = 2;
  nc.encoder_features = 4;
  nc.action_features = 32;
  nc.lstm_hidden = 32;
  nc.head_hidden = 32;
  nc.init_seed = 3;
  nn::PolicyNet net(nc);
  const int envs = 16, steps = 32, seq_len = 8;  // a sequence spans two episodes: masks matter
  PpoConfig pc;
  pc.set_n_envs(envs);
  pc.set_n_steps(steps);
  pc.set_seq_len(seq_len);
  pc.set_minibatch_size(128);
  pc.set_n_epochs(4);
  pc.set_learning_rate(2e-3f);
  pc.set_gamma(0.9f);
  pc.set_seed(4);
  PpoUpdater updater(pc, &net);
  constexpr int kHorizon = 4;
  BatchedEnv env([&] { return std::make_unique<testing::CueMemoryEnv>(kHorizon, 36, feed_forward); }, envs, 5, 0);
  RolloutCollector collector(&env, &net, 6);
  RolloutBatch batch;
  batch.Allocate(envs, steps, seq_len, nc.image_size, 9, nc.state_size());
  std::vector<FinishedEpisode> finished;
  Result r;
  for (int u = 0; u < max_updates; ++u) {
    finished.clear();
    collector.Collect(&batch, &finished);
    // The mean reward of the batch's decision steps (the only rewarded ones).
    double sum = 0;
    int n = 0;
    for (int64_t row = 0; row < batch.samples(); ++row) {
      if (!testing::CueMemoryEnv::IsDecisionStep(&batch.action_vec[row * 9], kHorizon)) continue;
      sum += batch.rewards[row];
      ++n;
    }
    r.final_mean = sum / std::max(1, n);
    if (r.final_mean >= 0.9 && r.updates_to_solve < 0) {
      r.updates_to_solve = u;
      break;
    }
    const UpdateStats s = updater.Update(batch);
    EXPECT_FALSE(s.skipped) << s.skip_reason;
  }
  return r;
}

TEST(MemoryTaskTest, LstmPolicySolvesWhatAFeedForwardPolicyCannot) {
  constexpr int kMaxUpdates = 150;
  const Result lstm = Train(false, kMaxUpdates);
  EXPECT_GE(lstm.updates_to_solve, 0) << "PPO+LSTM did not reach 0.9 mean reward in " << kMaxUpdates
                                      << " updates (last batch " << lstm.final_mean << ")";
  std::printf("[ info ] LSTM solved the cue task after %d updates\n", lstm.updates_to_solve);
  const Result ff = Train(true, std::max(lstm.updates_to_solve, 20) + 20);
  EXPECT_LT(ff.updates_to_solve, 0);
  EXPECT_LT(ff.final_mean, 0.7) << "a memoryless policy should be stuck near 0.5";
}

// The same task with bf16 products (network.precision bf16) in the learner and the collector.
TEST(MemoryTaskTest, Bf16LstmPolicySolvesTheTask) {
  if (!nn::CpuHasBf16()) GTEST_SKIP() << "this CPU has no AVX512_BF16";
  constexpr int kMaxUpdates = 150;
  const Result lstm = Train(false, kMaxUpdates, nn::Precision::kBf16);
  EXPECT_GE(lstm.updates_to_solve, 0) << "bf16 PPO+LSTM did not reach 0.9 mean reward in " << kMaxUpdates
                                      << " updates (last batch " << lstm.final_mean << ")";
  std::printf("[ info ] bf16 LSTM solved the cue task after %d updates\n", lstm.updates_to_solve);
}

}  // namespace
}  // namespace qs

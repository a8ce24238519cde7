// The in-process trainer (qs-train --in-process) on a tiny network: it runs its budget in whole
// updates, reports each to the callback and to metrics.jsonl in the learner's one format, writes
// weights that load into the network, and refuses a bad config before writing anything.
#include "deploy/apps/train/in_process_trainer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "common/error.h"
#include "common/io/temp_dir.h"
#include "common/nn/network_config.h"
#include "common/nn/policy_net.h"
#include "common/nn/weights_io.h"
#include "learner/service/metrics_log.h"

namespace qs {
namespace {

RunConfig Tiny() {
  RunConfig cfg;
  cfg.set_run_id("tiny");
  cfg.mutable_scenario()->set_preset("single-room");
  cfg.mutable_env()->set_max_steps(20);
  NetworkConfig* n = cfg.mutable_network();
  n->set_conv1_channels(4);
  n->set_conv2_channels(4);
  n->set_conv3_channels(4);
  n->set_encoder_features(16);
  n->set_action_features(8);
  n->set_lstm_hidden(16);
  n->set_head_hidden(8);
  PpoConfig* p = cfg.mutable_ppo();
  p->set_n_envs(2);
  p->set_n_steps(32);
  p->set_seq_len(16);
  p->set_minibatch_size(32);
  p->set_total_steps(3 * 64);
  cfg.mutable_storage()->set_record_rollouts(false);
  return cfg;
}

TEST(InProcessTrainerTest, RunsItsBudgetReportsEveryUpdateAndWritesWeightsThatLoad) {
  const io::TempDir tmp;
  TrainerOptions o;
  o.config = Tiny();
  o.run_dir = tmp / "run";
  o.threads = 1;
  o.checkpoint_every = 2;
  std::vector<TrainerProgress> seen;
  RunInProcessTraining(o, [&](const TrainerProgress& p) { seen.push_back(p); });
  ASSERT_EQ(seen.size(), 3u);
  for (size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].update, static_cast<int64_t>(i + 1));
    EXPECT_EQ(seen[i].env_steps, static_cast<int64_t>(64 * (i + 1)));
    EXPECT_EQ(seen[i].total_steps, 192);
  }
  const std::vector<TrainingMetrics> lines = ReadMetricsFile(o.run_dir + "/metrics.jsonl");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines.back().update(), 3u);
  EXPECT_EQ(lines.back().env_steps(), 192);
  EXPECT_EQ(lines.back().policy_version(), 3u);
  EXPECT_GT(lines.back().samples_per_s(), 0.0f);
  nn::PolicyNet net(nn::FromProto(o.config.network()));
  EXPECT_EQ(nn::LoadWeightsProto(nn::LoadWeightsFile(o.run_dir + "/checkpoints/weights.pb"), &net), 3u);
}

TEST(InProcessTrainerTest, ABadConfigIsRefusedBeforeAnythingIsWritten) {
  const io::TempDir tmp;
  TrainerOptions o;
  o.config = Tiny();
  o.config.mutable_ppo()->set_n_steps(30);  // not a multiple of seq_len 16
  o.run_dir = tmp / "run";
  EXPECT_THROW(RunInProcessTraining(o, {}), ConfigError);
  EXPECT_FALSE(std::filesystem::exists(o.run_dir + "/metrics.jsonl"));
}

}  // namespace
}  // namespace qs

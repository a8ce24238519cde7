// RunCheckpoints, in one process: a fresh run refuses a folder with checkpoints, a resume
// restores the saved state exactly, and the bare weights file follows every save.
#include "learner/service/run_checkpoints.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.h"
#include "common/nn/network_config.h"
#include "common/nn/policy_net.h"
#include "common/nn/weights_io.h"
#include "learner/ppo/ppo_updater.h"
#include "learner/service/run_folder.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

RunConfig TinyRun() {
  RunConfig r;
  r.set_run_id("ckpt-test");
  NetworkConfig* n = r.mutable_network();
  n->set_image_size(36);
  n->set_conv1_channels(2);
  n->set_conv2_channels(2);
  n->set_conv3_channels(2);
  n->set_encoder_features(4);
  n->set_action_features(4);
  n->set_lstm_hidden(4);
  n->set_head_hidden(4);
  return r;
}

// A tiny run's folder, network and updater.
struct TinyLearner {
  io::TempDir tmp;
  RunConfig run = TinyRun();
  RunFolder f = RunFolder::Create(tmp / "run", run);
  nn::PolicyNet net{nn::FromProto(run.network())};
  PpoUpdater updater{run.ppo(), &net};
};

TEST(RunCheckpointsTest, AFreshRunStartsAtZeroAndRefusesAFolderThatHasCheckpoints) {
  TinyLearner l;
  const RunConfig& run = l.run;
  const RunFolder& f = l.f;
  nn::PolicyNet& net = l.net;
  PpoUpdater& updater = l.updater;
  RunCheckpoints ckpt(f, 5);
  EXPECT_EQ(ckpt.Begin(false, run.run_id(), &updater), 0);
  ckpt.Save(updater, run, 0);
  try {
    RunCheckpoints(f, 5).Begin(false, run.run_id(), &updater);
    FAIL() << "an existing run was not refused";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ckpt-test"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--resume"), std::string::npos) << e.what();
  }
}

TEST(RunCheckpointsTest, ResumeRestoresTheSavedUpdaterAndTheWeightsFileMatches) {
  TinyLearner l;
  const RunConfig& run = l.run;
  const RunFolder& f = l.f;
  nn::PolicyNet& net = l.net;
  PpoUpdater& updater = l.updater;
  for (int64_t i = 0; i < net.num_params(); ++i) net.params()[i] += 0.001f * static_cast<float>(i % 7);
  RunCheckpoints(f, 5).Save(updater, run, 12);

  nn::PolicyNetConfig other = nn::FromProto(run.network());
  other.init_seed = 99;  // different starting weights: the resume must overwrite them
  nn::PolicyNet net2(other);
  PpoUpdater updater2(run.ppo(), &net2);
  EXPECT_EQ(RunCheckpoints(f, 5).Begin(true, run.run_id(), &updater2), 12);
  EXPECT_TRUE(std::equal(net.params(), net.params() + net.num_params(), net2.params()));
  EXPECT_EQ(updater2.version(), updater.version());

  const PolicyWeights w = nn::LoadWeightsFile(f.weights());
  nn::PolicyNet net3(other);
  nn::LoadWeightsProto(w, &net3);
  EXPECT_TRUE(std::equal(net.params(), net.params() + net.num_params(), net3.params()));
}

TEST(RunCheckpointsTest, ResumeWithoutACheckpointIsAnIoError) {
  TinyLearner l;
  const RunConfig& run = l.run;
  const RunFolder& f = l.f;
  nn::PolicyNet& net = l.net;
  PpoUpdater& updater = l.updater;
  EXPECT_THROW(RunCheckpoints(f, 5).Begin(true, run.run_id(), &updater), IoError);
}

// A model folder as models/NAME ships it: the weights, their version, and the learning curve.
TEST(RunCheckpointsTest, WarmStartTakesTheWeightsAndTheProgressButFreshAdam) {
  io::TempDir tmp;
  const RunConfig run = TinyRun();
  nn::PolicyNet trained(nn::FromProto(run.network()));
  for (int64_t i = 0; i < trained.num_params(); ++i) trained.params()[i] += 0.002f * static_cast<float>(i % 5);
  const std::string model = tmp / "model";
  std::filesystem::create_directories(model);
  nn::SaveWeightsFile(model + "/weights.pb", nn::ToWeightsProto(trained, 37));
  {
    std::ofstream m(model + "/metrics.jsonl");
    m << "{\"update\": \"39\", \"policy_version\": \"36\", \"env_steps\": \"319488\"}\n"
      << "{\"update\": \"40\", \"policy_version\": \"37\", \"env_steps\": \"327680\", \"episodes\": {\"episodes\": 3}}\n";
  }
  nn::PolicyNet net(nn::FromProto(run.network()));
  PpoUpdater updater(run.ppo(), &net);
  EXPECT_EQ(RunCheckpoints::WarmStart(model, &updater), 40);
  EXPECT_EQ(updater.version(), 37u);
  EXPECT_EQ(updater.env_steps(), 327680);
  EXPECT_TRUE(std::equal(trained.params(), trained.params() + trained.num_params(), net.params()));
  EXPECT_EQ(updater.optimizer().step(), 0);
  EXPECT_TRUE(std::all_of(updater.optimizer().m().begin(), updater.optimizer().m().end(), [](float x) { return x == 0; }));
}

// With ppo.normalize_reward, the return scale goes on from the last metrics line's statistics;
// unusable ones are refused naming the file, and a line without them (an older folder) starts
// the scale afresh.
TEST(RunCheckpointsTest, WarmStartGoesOnWithTheReturnScaleOfTheLastLine) {
  io::TempDir tmp;
  RunConfig run = TinyRun();
  run.mutable_ppo()->set_normalize_reward(true);
  nn::PolicyNet trained(nn::FromProto(run.network()));
  const std::string model = tmp / "model";
  std::filesystem::create_directories(model);
  nn::SaveWeightsFile(model + "/weights.pb", nn::ToWeightsProto(trained, 5));
  auto last_line = [&](const std::string& stats) {
    std::ofstream(model + "/metrics.jsonl")
        << "{\"update\": \"4\", \"env_steps\": \"32768\", \"return_stats\": {\"count\": 1, \"mean\": 0, \"m2\": 0}}\n"
        << "{\"update\": \"5\", \"env_steps\": \"40960\"" << stats << "}\n";
  };
  nn::PolicyNet net(nn::FromProto(run.network()));
  PpoUpdater updater(run.ppo(), &net);
  last_line(", \"return_stats\": {\"count\": 40960, \"mean\": 3.5, \"m2\": 163840}");
  EXPECT_EQ(RunCheckpoints::WarmStart(model, &updater), 5);
  EXPECT_EQ(updater.return_scale().count(), 40960);
  EXPECT_EQ(updater.return_scale().mean(), 3.5);
  EXPECT_FLOAT_EQ(updater.return_scale().scale(), 0.5f);  // variance 163840 / 40960 = 4

  last_line(", \"return_stats\": {\"count\": 40960, \"mean\": 3.5, \"m2\": -1}");
  PpoUpdater bad(run.ppo(), &net);
  try {
    RunCheckpoints::WarmStart(model, &bad);
    FAIL() << "negative m2 was taken";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("metrics.jsonl: return_stats count or m2 below 0"), std::string::npos) << e.what();
  }
  EXPECT_EQ(bad.return_scale().count(), 0);
  EXPECT_EQ(bad.version(), 0u);  // nothing was restored

  last_line("");
  PpoUpdater older(run.ppo(), &net);
  EXPECT_EQ(RunCheckpoints::WarmStart(model, &older), 5);
  EXPECT_EQ(older.return_scale().count(), 0);
  EXPECT_EQ(older.env_steps(), 40960);
}

TEST(RunCheckpointsTest, WarmStartErrorsNameTheMissingFile) {
  io::TempDir tmp;
  const RunConfig run = TinyRun();
  nn::PolicyNet net(nn::FromProto(run.network()));
  PpoUpdater updater(run.ppo(), &net);
  const std::string model = tmp / "model";
  std::filesystem::create_directories(model);
  nn::SaveWeightsFile(model + "/weights.pb", nn::ToWeightsProto(net, 1));
  try {
    RunCheckpoints::WarmStart(model, &updater);
    FAIL() << "no error without metrics.jsonl";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("metrics.jsonl"), std::string::npos) << e.what();
  }
  std::ofstream(model + "/metrics.jsonl") << "not json\n";
  EXPECT_THROW(RunCheckpoints::WarmStart(model, &updater), IoError);
}

}  // namespace
}  // namespace qs

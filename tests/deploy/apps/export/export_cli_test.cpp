// qs-export and the onboard example (deploy/examples/onboard_policy.cpp) as built binaries: an
// export of a model folder with its reference run, which the example, linking only OpenCV,
// replays with the same actions; and each bad input as a one-line error naming the problem.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/config/text_config.h"
#include "common/nn/weights_io.h"
#include "deploy/apps/export/policy_metadata.h"
#include "deploy/apps/export/policy_onnx.h"
#include "learner/checkpoint_store.h"
#include "learner/ppo/ppo_updater.h"
#include "tests/deploy/apps/export/export_check.h"
#include "tests/integration/process.h"
#include "common/io/temp_dir.h"

namespace qs::exporter {
namespace {
namespace fs = std::filesystem;

struct Outcome {
  int code = -1;
  std::string out;
};

Outcome RunBinary(std::vector<std::string> argv) {
  Outcome o;
  o.code = qs::RunToCompletion(argv, &o.out);
  return o;
}

void ExpectOneLineError(const Outcome& o, const std::string& needle) {
  EXPECT_NE(o.code, 0) << o.out;
  EXPECT_NE(o.out.find(needle), std::string::npos) << o.out;
  EXPECT_EQ(std::count(o.out.begin(), o.out.end(), '\n'), 1) << o.out;
}

class ExportCliTest : public ::testing::Test {
 protected:
  // models/NAME as the repository ships them: weights.pb and the run's config.pbtxt, for a
  // reduced network with the shipped options.
  std::string ModelFolder() {
    NetworkConfig n = check::ReducedNetwork();
    n.set_head_hidden_first(8);
    n.set_critic_lstm(true);
    RunConfig cfg;
    cfg.mutable_scenario()->set_preset("multi-room");
    *cfg.mutable_network() = n;
    nn::PolicyNet net(nn::FromProto(n));
    check::SharpenPolicy(&net);
    const std::string dir = tmp_ / "model";
    fs::create_directories(dir);
    nn::SaveWeightsFile(dir + "/weights.pb", nn::ToWeightsProto(net, 9));
    std::ofstream(dir + "/config.pbtxt") << ToTextConfig(cfg);
    return dir;
  }

  const qs::io::TempDir tmp_;
};

TEST_F(ExportCliTest, ExportsAModelFolderThatTheOnboardExampleReplays) {
  const std::string model = ModelFolder(), onnx = tmp_ / "model.onnx", episode = tmp_ / "episode";
  const Outcome e = RunBinary({QS_EXPORT_BINARY, "--policy", model, "--onnx", onnx, "--episode", episode,
                         "--episode-steps", "40", "--episode-seed", "3"});
  ASSERT_EQ(e.code, 0) << e.out;
  EXPECT_NE(e.out.find("fixed16 weights"), std::string::npos) << e.out;
  ASSERT_TRUE(fs::is_regular_file(episode + "/steps.csv"));
  EXPECT_TRUE(fs::is_regular_file(episode + "/step-0039-global_map.png"));
  const Outcome r = RunBinary({QS_ONBOARD_BINARY, onnx, episode});
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("40 steps, 40 actions as recorded, 0 differ"), std::string::npos) << r.out;
  // It acts as the headline results do, sampled with a seeded stream; argmax one flag away. The
  // sampled actions are the seed's alone: the same seed, the same actions.
  EXPECT_NE(r.out.find("acted by sampling (--sample-seed 1)"), std::string::npos) << r.out;
  const Outcome a = RunBinary({QS_ONBOARD_BINARY, onnx, episode, "--argmax"});
  EXPECT_EQ(a.code, 0) << a.out;
  EXPECT_NE(a.out.find("acted by the most probable action (--argmax)"), std::string::npos) << a.out;
  const Outcome p1 = RunBinary({QS_ONBOARD_BINARY, onnx, episode, "--print", "--sample-seed", "5"});
  const Outcome p2 = RunBinary({QS_ONBOARD_BINARY, onnx, episode, "--print", "--sample-seed", "5"});
  auto steps_of = [](const std::string& out) { return out.substr(0, out.find("onboard_policy:")); };  // no timings
  EXPECT_EQ(steps_of(p1.out), steps_of(p2.out));
  EXPECT_NE(p1.out.find("step 39: acts "), std::string::npos) << p1.out;

  // The example's check is not vacuous: recorded actions it does not reproduce fail it.
  std::ifstream in(episode + "/steps.csv");
  std::string csv((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), line;
  std::istringstream rows(csv);
  std::string edited;
  for (int row = 0; std::getline(rows, line); ++row) {
    if (row == 5) {  // step 4: record another action
      std::vector<std::string> v;
      std::stringstream cells(line);
      for (std::string cell; std::getline(cells, cell, ',');) v.push_back(cell);
      v[2 + 9] = std::to_string((std::stoi(v[2 + 9]) + 1) % 6);
      line.clear();
      for (size_t i = 0; i < v.size(); ++i) line += (i ? "," : "") + v[i];
    }
    edited += line + "\n";
  }
  std::ofstream(episode + "/steps.csv") << edited;
  const Outcome bad = RunBinary({QS_ONBOARD_BINARY, onnx, episode});
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("1 of 40 actions differ"), std::string::npos) << bad.out;
}

TEST_F(ExportCliTest, RefusesWeightsOfAnotherLayout) {
  // Reduced weights given with no config: the default (thesis) network has another layout.
  const std::string model = ModelFolder();
  ExpectOneLineError(RunBinary({QS_EXPORT_BINARY, "--policy", model + "/weights.pb", "--onnx", tmp_ / "x.onnx"}),
                     "weights of a layout this run config's network does not have");
  EXPECT_FALSE(fs::exists(tmp_ / "x.onnx"));
}

TEST_F(ExportCliTest, RefusesAnOutputPathThatCannotBeWritten) {
  const std::string model = ModelFolder();
  ExpectOneLineError(RunBinary({QS_EXPORT_BINARY, "--policy", model, "--onnx", tmp_ / "no-such-folder/m.onnx"}),
                     "cannot be written");
  ExpectOneLineError(RunBinary({QS_EXPORT_BINARY, "--policy", model, "--onnx", tmp_.path()}), "is a folder");
}

TEST_F(ExportCliTest, RefusesBadFlags) {
  const std::string model = ModelFolder();
  ExpectOneLineError(RunBinary({QS_EXPORT_BINARY, "--policy", model, "--onnx", tmp_ / "m.onnx", "--weight-format", "int8"}),
                     "--weight-format int8");
  ExpectOneLineError(RunBinary({QS_EXPORT_BINARY, "--onnx", tmp_ / "m.onnx"}), "--policy: required");
  ExpectOneLineError(RunBinary({QS_EXPORT_BINARY, "--policy", tmp_ / "missing", "--onnx", tmp_ / "m.onnx"}),
                     "neither a weights file nor a model folder");
  fs::remove(model + "/weights.pb");
  ExpectOneLineError(RunBinary({QS_EXPORT_BINARY, "--policy", model, "--onnx", tmp_ / "m.onnx"}), "without weights.pb");
}

// qs-export weights: a checkpoint's weights as a weights file, in fp32 or fp16, read back by the
// one loader; a weights file converted to fp16; bad input named, nothing written.
TEST_F(ExportCliTest, WeightsFromACheckpointInFp32AndFp16) {
  RunConfig cfg;
  *cfg.mutable_network() = check::ReducedNetwork();
  nn::PolicyNet net(nn::FromProto(cfg.network()));
  check::SharpenPolicy(&net);
  PpoUpdater updater(cfg.ppo(), &net);
  updater.Restore(12, 98304);
  const std::string ckpt = CheckpointStore(tmp_ / "ckpts", 1).Save(updater, cfg);
  const Outcome fp32 = RunBinary({QS_EXPORT_BINARY, "weights", ckpt, tmp_ / "w.pb"});
  ASSERT_EQ(fp32.code, 0) << fp32.out;
  EXPECT_NE(fp32.out.find("policy v12 from " + ckpt + " (checkpoint: update 0, 98304 env steps), fp32"), std::string::npos)
      << fp32.out;
  nn::PolicyNet back(nn::FromProto(cfg.network()));
  EXPECT_EQ(nn::LoadWeightsProto(nn::LoadWeightsFile(tmp_ / "w.pb"), &back), 12u);
  EXPECT_TRUE(std::equal(net.params(), net.params() + net.num_params(), back.params()));

  const Outcome fp16 = RunBinary({QS_EXPORT_BINARY, "weights", tmp_ / "w.pb", tmp_ / "w16.pb", "--fp16"});
  ASSERT_EQ(fp16.code, 0) << fp16.out;
  EXPECT_NE(fp16.out.find("(weights file), fp16"), std::string::npos) << fp16.out;
  EXPECT_LT(fs::file_size(tmp_ / "w16.pb"), 0.6 * fs::file_size(tmp_ / "w.pb"));
  EXPECT_EQ(nn::LoadWeightsProto(nn::LoadWeightsFile(tmp_ / "w16.pb"), &back), 12u);
  for (int64_t i = 0; i < net.num_params(); ++i)
    ASSERT_EQ(back.params()[i], static_cast<float>(Eigen::half(net.params()[i]))) << "parameter " << i;

  const Outcome info = RunBinary({QS_EXPORT_BINARY, "info", tmp_ / "w16.pb"});
  EXPECT_EQ(info.code, 0) << info.out;
  EXPECT_NE(info.out.find("policy v12, " + std::to_string(net.num_params()) + " parameters in fp16"), std::string::npos)
      << info.out;
  EXPECT_NE(RunBinary({QS_EXPORT_BINARY, "info", tmp_ / "w.pb"}).out.find("parameters in fp32"), std::string::npos);
  ExpectOneLineError(RunBinary({QS_EXPORT_BINARY, "info", ckpt}), "info:");
  ExpectOneLineError(RunBinary({QS_EXPORT_BINARY, "weights", tmp_ / "w16.pb", tmp_ / "w16b.pb", "--fp16"}),
                     "fp16 parameters already");
  std::ofstream(tmp_ / "junk.pb") << "not a protobuf at all";
  ExpectOneLineError(RunBinary({QS_EXPORT_BINARY, "weights", tmp_ / "junk.pb", tmp_ / "x.pb"}),
                     "is neither a checkpoint");
  ExpectOneLineError(RunBinary({QS_EXPORT_BINARY, "weights", tmp_ / "w.pb"}), "give IN");
  ExpectOneLineError(RunBinary({QS_EXPORT_BINARY, "weights", tmp_ / "w.pb", tmp_ / "no-such-folder/x.pb"}),
                     "cannot be written");
  ExpectOneLineError(RunBinary({QS_EXPORT_BINARY, "weigths", "a", "b"}), "unknown command 'weigths'");
  EXPECT_FALSE(fs::exists(tmp_ / "x.pb"));
  EXPECT_FALSE(fs::exists(tmp_ / "w16b.pb"));
}

// The run-config flags every binary shares (tests/integration/bad_command_line_test.cpp's cases).
TEST_F(ExportCliTest, RefusesBadRunConfigs) {
  const std::string model = ModelFolder(), onnx = tmp_ / "m.onnx";
  std::ofstream(tmp_ / "unknown_field.pbtxt") << "bogus_field: 1\n";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--bogus-flag", "1"}, "--bogus-flag"},
      {{"--set", "ppo.no_such_key=1"}, "ppo.no_such_key"},
      {{"--set", "env.max_steps=0"}, "env.max_steps"},
      {{"--set", "network.lstm_hidden=0"}, "network.lstm_hidden"},
      {{"--config", tmp_ / "missing.pbtxt"}, "missing.pbtxt"},
      {{"--config", tmp_ / "unknown_field.pbtxt"}, "bogus_field"},
  };
  for (const auto& [extra, needle] : cases) {
    std::vector<std::string> argv = {QS_EXPORT_BINARY, "--policy", model, "--onnx", onnx};
    argv.insert(argv.end(), extra.begin(), extra.end());
    ExpectOneLineError(RunBinary(argv), needle);
  }
  EXPECT_FALSE(fs::exists(onnx));
}

TEST_F(ExportCliTest, OnboardExampleRefusesAFileThatIsNotOnnx) {
  const std::string model = ModelFolder(), episode = tmp_ / "episode";
  fs::create_directories(episode);
  std::ofstream(tmp_ / "text.onnx") << "this is not a model\n";
  ExpectOneLineError(RunBinary({QS_ONBOARD_BINARY, tmp_ / "text.onnx", episode}), "not an ONNX model");
  // A protobuf of another kind (our weights file) is not an ONNX model either.
  ExpectOneLineError(RunBinary({QS_ONBOARD_BINARY, model + "/weights.pb", episode}), "not an ONNX model");
  ExpectOneLineError(RunBinary({QS_ONBOARD_BINARY, tmp_ / "missing.onnx", episode}), "cannot be read");
}

TEST_F(ExportCliTest, OnboardExampleRefusesAnOnnxModelWithOtherMetadata) {
  const RunConfig cfg = [] {
    RunConfig c;
    *c.mutable_network() = check::ReducedNetwork();
    return c;
  }();
  nn::PolicyNet net(nn::FromProto(cfg.network()));
  PolicyOnnxOptions o;
  o.network = cfg.network();
  onnx::ModelProto model = PolicyToOnnx(net, o);
  const std::string episode = tmp_ / "episode";
  fs::create_directories(episode);
  // Another interface version: a valid ONNX model this program does not know how to feed.
  for (auto& e : *model.mutable_metadata_props())
    if (e.key() == kFormatKey) e.set_value("quadsearch-policy-step-2");
  WriteOnnxFile(tmp_ / "v2.onnx", model);
  ExpectOneLineError(RunBinary({QS_ONBOARD_BINARY, tmp_ / "v2.onnx", episode}),
                     "quadsearch.format is 'quadsearch-policy-step-2', expected 'quadsearch-policy-step-1'");
  // No quadsearch metadata at all (some other ONNX model).
  model.clear_metadata_props();
  WriteOnnxFile(tmp_ / "plain.onnx", model);
  ExpectOneLineError(RunBinary({QS_ONBOARD_BINARY, tmp_ / "plain.onnx", episode}), "quadsearch.format is 'missing'");
}

}  // namespace
}  // namespace qs::exporter

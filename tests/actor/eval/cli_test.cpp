// qs-eval's bad-input handling, through real runs of the built binary: one line on stderr,
// a non-zero exit, no result folder left behind. And a network checkpoint that does run.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "actor/eval/results_io.h"
#include "common/nn/policy_net.h"
#include "common/nn/weights_io.h"
#include "tests/integration/process.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {
namespace fs = std::filesystem;

struct Outcome {
  int code = -1;
  std::string err;
};

// qs-eval with args (words split at spaces), stdout to /dev/null, stderr to a file.
Outcome RunEval(const std::string& args, const fs::path& tmp) {
  const std::string err_file = (tmp / "stderr.txt").string();
  std::vector<std::string> argv = {QS_EVAL_BINARY};
  std::istringstream words(args);
  for (std::string w; words >> w;) argv.push_back(w);
  const pid_t pid = testing::SpawnStderrTo(argv, err_file);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  Outcome o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.err = ReadTextFile(err_file);
  return o;
}

class EvalCli : public ::testing::Test {
 protected:
  // Expects failure with one line naming `needle`, and no results under out/.
  void ExpectError(const std::string& args, const std::string& needle) {
    const Outcome o = RunEval(args + " --out " + (tmp_ / "out").string(), tmp_);
    EXPECT_NE(o.code, 0) << args;
    EXPECT_NE(o.err.find(needle), std::string::npos) << args << "\n" << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_TRUE(!fs::exists(tmp_ / "out") || fs::is_empty(tmp_ / "out")) << args;
  }

  static std::string Short() { return " --episodes 2 --set env.max_steps=4 --media 0 --no-plots --threads 1"; }

  // A tiny network (fast) and the --set flags that describe it.
  std::string TinyCheckpoint(const std::string& name) {
    NetworkConfig cfg;
    cfg.set_conv1_channels(2);
    cfg.set_conv2_channels(2);
    cfg.set_conv3_channels(2);
    cfg.set_encoder_features(8);
    cfg.set_action_features(4);
    cfg.set_lstm_hidden(8);
    cfg.set_head_hidden(4);
    nn::PolicyNet net(nn::FromProto(cfg));
    const std::string path = (tmp_ / name).string();
    nn::SaveWeightsFile(path, nn::ToWeightsProto(net, 7));
    return path;
  }
  static std::string TinyFlags() {
    return " --set network.conv1_channels=2 --set network.conv2_channels=2 --set network.conv3_channels=2"
           " --set network.encoder_features=8 --set network.action_features=4 --set network.lstm_hidden=8"
           " --set network.head_hidden=4";
  }

  const io::TempDir tmp_dir_;
  const fs::path tmp_{tmp_dir_.path()};
};

TEST_F(EvalCli, UnknownPolicy) { ExpectError("--policy gredy --scenario multi-room" + Short(), "--policy gredy"); }
TEST_F(EvalCli, UnknownScenario) { ExpectError("--policy greedy --scenario two-rooms" + Short(), "two-rooms"); }
TEST_F(EvalCli, MissingPolicy) { ExpectError("--scenario multi-room" + Short(), "--policy"); }
TEST_F(EvalCli, UnknownFlag) { ExpectError("--policy greedy --scenario multi-room --episode 3", "--episode"); }
TEST_F(EvalCli, SeedsOutsideTheEvaluationRange) { ExpectError("--policy random --scenario multi-room --seed-base 100000" + Short(), "evaluation seed range"); }
TEST_F(EvalCli, UnknownCommand) { ExpectError("comapre a b", "comapre"); }

TEST_F(EvalCli, TruncatedCheckpoint) {
  const std::string good = TinyCheckpoint("good.pb");
  const std::string text = ReadTextFile(good);
  WriteTextFile((tmp_ / "cut.pb").string(), text.substr(0, text.size() / 2));
  ExpectError("--policy " + (tmp_ / "cut.pb").string() + " --scenario multi-room" + TinyFlags() + Short(), "cut.pb");
}

TEST_F(EvalCli, GarbageCheckpoint) {
  WriteTextFile((tmp_ / "junk.pb").string(), "this is not a protobuf \xff\xff\xff\xff");
  ExpectError("--policy " + (tmp_ / "junk.pb").string() + " --scenario multi-room" + Short(), "junk.pb");
}

TEST_F(EvalCli, CheckpointOfAnotherLayout) {
  // Tiny weights, but the run config describes the thesis network.
  const std::string path = TinyCheckpoint("tiny.pb");
  ExpectError("--policy " + path + " --scenario multi-room" + Short(), "does not fit the network");
}

TEST_F(EvalCli, UnwritableOutputFolder) {
  WriteTextFile((tmp_ / "afile").string(), "");
  const Outcome o = RunEval("--policy random --scenario multi-room" + Short() + " --out " + (tmp_ / "afile" / "x").string(), tmp_);
  EXPECT_NE(o.code, 0);
  EXPECT_NE(o.err.find("output folder"), std::string::npos) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
}

TEST_F(EvalCli, CompareOfAFolderWithoutResults) {
  fs::create_directories(tmp_ / "empty");
  ExpectError("compare " + (tmp_ / "empty").string(), "summary.json");
}

// A shipped model folder (models/NAME): weights.pb evaluated with the folder's config.pbtxt.
TEST_F(EvalCli, ModelFolderRunsWithItsOwnConfig) {
  fs::create_directories(tmp_ / "model");
  fs::rename(TinyCheckpoint("tiny.pb"), tmp_ / "model" / "weights.pb");
  WriteTextFile((tmp_ / "model" / "config.pbtxt").string(),
                "network { conv1_channels: 2 conv2_channels: 2 conv3_channels: 2 encoder_features: 8 "
                "action_features: 4 lstm_hidden: 8 head_hidden: 4 }\n");
  const Outcome o = RunEval("--policy " + (tmp_ / "model").string() + " --scenario single-room" + Short() + " --out " +
                                (tmp_ / "out").string(),
                            tmp_);
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(ReadEpisodesCsv((tmp_ / "out" / "model-single-room" / "episodes.csv").string()).size(), 2u);
}

TEST_F(EvalCli, ModelFolderWhoseWeightsDoNotFitItsConfig) {
  fs::create_directories(tmp_ / "model");
  fs::rename(TinyCheckpoint("tiny.pb"), tmp_ / "model" / "weights.pb");
  WriteTextFile((tmp_ / "model" / "config.pbtxt").string(), "run_id: \"thesis-net\"\n");  // the thesis network
  ExpectError("--policy " + (tmp_ / "model").string() + " --scenario multi-room" + Short(), "model/weights.pb does not fit");
}

TEST_F(EvalCli, ModelFolderWithoutWeights) {
  fs::create_directories(tmp_ / "model");
  WriteTextFile((tmp_ / "model" / "config.pbtxt").string(), "");
  ExpectError("--policy " + (tmp_ / "model").string() + " --scenario multi-room" + Short(), "without weights.pb");
}

TEST_F(EvalCli, CheckpointRuns) {
  const std::string path = TinyCheckpoint("tiny.pb");
  const Outcome o = RunEval("--policy " + path + " --scenario single-room" + TinyFlags() + Short() + " --out " + (tmp_ / "out").string(), tmp_);
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(ReadEpisodesCsv((tmp_ / "out" / "tiny-single-room" / "episodes.csv").string()).size(), 2u);
}

}  // namespace
}  // namespace qs

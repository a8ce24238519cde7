// Every binary, given a bad flag, value or config field, exits non-zero with ONE line on stderr
// that names the flag or field (docs/design.md §3 "Bad input"; common/cli.h RunMain). Real
// binaries, each started as a user would; one that does not refuse within 30 s fails the test.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/integration/process.h"
#include "tests/integration/run_helpers.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

struct Case {
  std::vector<std::string> argv;
  std::string names;  // what the one line must contain
};

class BadCommandLineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ofstream(dir_ / "unknown_field.pbtxt") << "ppo { seq_len: 16 bogus_field: 3 }\n";
    std::ofstream(dir_ / "out_of_range.pbtxt") << "ppo { seq_len: -4 }\n";
    std::ofstream(dir_ / "syntax.pbtxt") << "ppo { seq_len: 16\n";
  }

  // Runs c.argv with stdout to /dev/null and stderr to a file; checks the exit and the line.
  void Check(const Case& c) {
    std::string cmd;
    for (const auto& a : c.argv) cmd += a + " ";
    SCOPED_TRACE(cmd);
    const std::string err_path = (dir_ / "stderr").string();
    pid_t pid = 0;
    ASSERT_NO_THROW(pid = testing::SpawnStderrTo(c.argv, err_path));
    const int status = testing::WaitExit(pid, 30s);
    if (status == -1) {
      kill(pid, SIGKILL);
      testing::WaitExit(pid, 5s);
    }
    ASSERT_NE(status, -1) << "did not refuse; it ran";
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 0) << "exit status " << status;
    std::istringstream err(testing::ReadText(err_path));
    std::vector<std::string> lines;
    for (std::string line; std::getline(err, line);) {
      if (!line.empty()) lines.push_back(line);
    }
    ASSERT_EQ(lines.size(), 1u) << testing::ReadText(err_path);
    EXPECT_NE(lines[0].find(c.names), std::string::npos) << lines[0];
  }

  // What every binary that reads a run preset must refuse.
  // What every binary that reads a run preset must refuse; `rest` makes the command otherwise good.
  std::vector<Case> RunConfigCases(const std::string& bin, const std::vector<std::string>& rest = {}) const {
    std::vector<Case> cases = {{{bin, "--bogus-flag", "1"}, "--bogus-flag"},
                               {{bin, "--set", "ppo.no_such_key=1"}, "ppo.no_such_key"},
                               {{bin, "--set", "ppo.seq_len=sixteen"}, "ppo.seq_len"},
                               {{bin, "--set", "ppo.seq_len"}, "ppo.seq_len"},
                               {{bin, "--set", "env.max_steps=0"}, "env.max_steps"},
                               {{bin, "--config", (dir_ / "missing.pbtxt").string()}, "missing.pbtxt"},
                               {{bin, "--config", (dir_ / "unknown_field.pbtxt").string()}, "bogus_field"},
                               {{bin, "--config", (dir_ / "syntax.pbtxt").string()}, "syntax.pbtxt"},
                               {{bin, "--config"}, "--config"}};
    for (Case& c : cases) c.argv.insert(c.argv.end(), rest.begin(), rest.end());
    return cases;
  }

  const io::TempDir tmp_;
  const fs::path dir_{tmp_.path()};
  const std::string domain_ = std::to_string(testing::DomainAt(23));
};

TEST_F(BadCommandLineTest, QsLearner) {
  const std::string runs = (dir_ / "runs").string();
  for (const Case& c : RunConfigCases(QS_LEARNER_BIN, {"--runs-dir", runs})) Check(c);
  Check({{QS_LEARNER_BIN, "--runs-dir", runs, "--config", (dir_ / "out_of_range.pbtxt").string()}, "ppo.seq_len"});
  Check({{QS_LEARNER_BIN, "--runs-dir", runs, "--checkpoint-every", "0"}, "--checkpoint-every"});
  Check({{QS_LEARNER_BIN, "--runs-dir", runs, "--env-steps", "many"}, "--env-steps"});
  Check({{QS_LEARNER_BIN, "--runs-dir", runs, "--run", "a b"}, "run_id"});
  Check({{QS_LEARNER_BIN, "--runs-dir", runs, "--domain", "999"}, "domain"});
  Check({{QS_LEARNER_BIN, "--runs-dir", runs, "--set", "network.image_size=1024", "--set",
          "network.encoder_features=8192"}, "network"});
}

TEST_F(BadCommandLineTest, QsActor) {
  Check({{QS_ACTOR_BIN, "--bogus-flag"}, "--bogus-flag"});
  Check({{QS_ACTOR_BIN, "--domain", domain_}, "--run"});
  Check({{QS_ACTOR_BIN, "--run", "a/b", "--domain", domain_}, "--run"});
  Check({{QS_ACTOR_BIN, "--run", "r", "--envs", "0", "--domain", domain_}, "--envs"});
  Check({{QS_ACTOR_BIN, "--run", "r", "--envs", "four", "--domain", domain_}, "--envs"});
  Check({{QS_ACTOR_BIN, "--run", "r", "--actor-id", "-1", "--domain", domain_}, "--actor-id"});
  Check({{QS_ACTOR_BIN, "--run", "r", "--domain", "231"}, "domain"});
  Check({{QS_ACTOR_BIN, "--run", "r", "--nice", "-5", "--domain", domain_}, "--nice"});
  Check({{QS_ACTOR_BIN, "--run", "r", "--log-level", "loud", "--domain", domain_}, "--log-level"});
}

TEST_F(BadCommandLineTest, QsTrain) {
  const std::string runs = (dir_ / "runs").string();
  for (const Case& c : RunConfigCases(QS_TRAIN_BIN, {"--runs-dir", runs})) Check(c);
  Check({{QS_TRAIN_BIN, "--runs-dir", runs, "--config", (dir_ / "out_of_range.pbtxt").string()}, "ppo.seq_len"});
  Check({{QS_TRAIN_BIN, "--runs-dir", runs, "--actors", "0"}, "--actors"});
  Check({{QS_TRAIN_BIN, "--runs-dir", runs, "--envs", "x"}, "--envs"});
  Check({{QS_TRAIN_BIN, "--runs-dir", runs, "--envs", "0"}, "--envs"});
  Check({{QS_TRAIN_BIN, "--runs-dir", runs, "--nice", "20"}, "--nice"});
  Check({{QS_TRAIN_BIN, "--runs-dir", runs, "--set", "network.lstm_hidden=0"}, "network.lstm_hidden"});
  Check({{QS_TRAIN_BIN, "--runs-dir", runs, "--in-process", "--threads", "0"}, "--threads"});
}

TEST_F(BadCommandLineTest, QsMonitor) {
  Check({{QS_MONITOR_BIN, "--bogus-flag"}, "--bogus-flag"});
  Check({{QS_MONITOR_BIN, "--domain", domain_}, "--run"});
  Check({{QS_MONITOR_BIN, "--run", "r", "--once", "--timeout", "soon", "--domain", domain_}, "--timeout"});
  Check({{QS_MONITOR_BIN, "--run", "r", "--domain", "-3"}, "domain"});
}

TEST_F(BadCommandLineTest, QsEval) {
  const std::string out = (dir_ / "eval").string();
  for (const Case& c : RunConfigCases(QS_EVAL_BIN, {"--policy", "random", "--scenario", "single-room", "--out", out}))
    Check(c);
  Check({{QS_EVAL_BIN, "--scenario", "single-room", "--out", out}, "--policy"});
  Check({{QS_EVAL_BIN, "--policy", "greedy", "--scenario", "no-such-room", "--out", out}, "no-such-room"});
  Check({{QS_EVAL_BIN, "--policy", "greedy", "--scenario", "single-room", "--episodes", "-3", "--out", out}, "--episodes"});
  Check({{QS_EVAL_BIN, "--policy", (dir_ / "none.pb").string(), "--scenario", "single-room", "--out", out}, "none.pb"});
}

TEST_F(BadCommandLineTest, QsRender) {
  for (const Case& c : RunConfigCases(QS_RENDER_BIN, {"--out", (dir_ / "render").string()})) Check(c);
  Check({{QS_RENDER_BIN, "--episode-steps", "-1", "--out", (dir_ / "render").string()}, "--episode-steps"});
  Check({{QS_RENDER_BIN, "--seed", "x", "--out", (dir_ / "render").string()}, "--seed"});
}

TEST_F(BadCommandLineTest, QsBench) {
  Check({{QS_BENCH_BIN, "no-such-bench"}, "no-such-bench"});
  Check({{QS_BENCH_BIN, "nn", "--bogus-flag"}, "--bogus-flag"});
  Check({{QS_BENCH_BIN, "env", "--bogus-flag"}, "--bogus-flag"});
}

// DDS Security (docs/reliability.md, "Security"): a bad keystore stops every service binary
// before anything starts, in one line naming the file; none ever runs unsecured instead.
TEST_F(BadCommandLineTest, SecurityFlagsNameTheBadFile) {
  const std::string ks = (dir_ / "keystore").string(), runs = (dir_ / "runs").string();
  std::string out;
  ASSERT_EQ(RunToCompletion({QS_KEYS_BIN, "init", ks, "--run", "r"}, &out), 0) << out;
  for (const char* id : {"learner", "actor-0", "monitor"}) {
    ASSERT_EQ(RunToCompletion({QS_KEYS_BIN, "add", ks, id}, &out), 0) << out;
  }
  ASSERT_EQ(RunToCompletion({QS_KEYS_BIN, "add", ks, "actor-1", "--days", "-1"}, &out), 0) << out;  // expired
  const fs::path learner = fs::path(ks) / "identities/learner";
  fs::copy_file(learner / "permissions.xml", learner / "permissions.p7s", fs::copy_options::overwrite_existing);
  const std::string missing = (dir_ / "no-keystore").string();
  const std::vector<std::string> actor = {QS_ACTOR_BIN, "--run", "r", "--domain", domain_};
  const std::vector<std::string> monitor = {QS_MONITOR_BIN, "--run", "r", "--domain", domain_};
  const std::vector<std::string> learner_cmd = {QS_LEARNER_BIN, "--runs-dir", runs, "--domain", domain_};
  for (const auto& cmd : {actor, monitor, learner_cmd}) {
    auto with = [&](std::vector<std::string> extra) {
      std::vector<std::string> argv = cmd;
      argv.insert(argv.end(), extra.begin(), extra.end());
      return argv;
    };
    Check({with({"--keystore", missing}), missing + ": no such keystore folder"});
    Check({with({"--identity", "actor-0"}), "--identity: needs --keystore"});
    Check({with({"--keystore", ks, "--identity", "nobody"}), "identities/nobody: no such identity"});
  }
  Check({{QS_ACTOR_BIN, "--run", "r", "--domain", domain_, "--actor-id", "1", "--keystore", ks},
         "identities/actor-1/cert.pem: certificate expired on"});
  Check({{QS_LEARNER_BIN, "--runs-dir", runs, "--domain", domain_, "--keystore", ks},
         "identities/learner/permissions.p7s: not an S/MIME signed file"});
  Check({{QS_TRAIN_BIN, "--runs-dir", runs, "--run", "r", "--domain", domain_, "--keystore", ks, "--actors", "2"},
         "identities/learner/permissions.p7s: not an S/MIME signed file"});
  Check({{QS_TRAIN_BIN, "--runs-dir", runs, "--secure", "--in-process"}, "--secure"});
  Check({{QS_TRAIN_BIN, "--runs-dir", runs, "--secure", "--identity", "learner"}, "--identity"});
}

#ifdef QS_REPLAY_BIN
TEST_F(BadCommandLineTest, QsReplay) {
  Check({{QS_REPLAY_BIN, "stats", "--bogus-flag"}, "--bogus-flag"});
  Check({{QS_REPLAY_BIN, "no-such-command"}, "no-such-command"});
}
#endif

}  // namespace
}  // namespace qs

// A learner and two actors, as real processes over loopback DDS, complete three PPO updates.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "common/nn/network_config.h"
#include "common/nn/policy_net.h"
#include "common/nn/weights_io.h"
#include "common/transport/participant.h"
#include "common/transport/reader.h"
#include "learner/checkpoint_store.h"
#include "proto/metrics.pb.h"
#include "proto/status.pb.h"
#include "tests/integration/process.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// A unique domain per test process, so concurrent test runs never see each other.
uint32_t TestDomain() { return 20 + static_cast<uint32_t>(getpid() % 200); }

std::string TinyConfig(const std::string& run, uint32_t domain) {
  return "run_id: \"" + run + "\"\n"
         "scenario { preset: \"multi-room\" }\n"
         "env { max_steps: 20 }\n"
         "network { conv1_channels: 4 conv2_channels: 4 conv3_channels: 4 encoder_features: 16 "
         "action_features: 8 lstm_hidden: 16 head_hidden: 8 }\n"
         "ppo { n_envs: 2 n_steps: 32 seq_len: 16 minibatch_size: 32 total_steps: 192 }\n"
         "transport { domain_id: " + std::to_string(domain) + " heartbeat_period_s: 0.2 }\n";
}

TEST(TrainOverDdsTest, LearnerAndTwoActorsCompleteThreeUpdates) {
  const io::TempDir tmp(::testing::Test::HasFailure);  // kept when the test fails: "see <dir>"
  const fs::path dir(tmp.path());
  const uint32_t domain = TestDomain();
  const std::string run = "it-three-updates-" + std::to_string(getpid());
  testing::KillOnExit cleanup{{"--run " + run + " ", dir.string()}};
  { std::ofstream(dir / "tiny.pbtxt") << TinyConfig(run, domain); }

  // The test listens like any subscriber would (qs-monitor does the same).
  TransportConfig tc;
  tc.set_domain_id(domain);
  Participant participant(tc, "test");
  Reader<TrainingMetrics> metrics(participant, kMetricsTopic, run, tc);
  Reader<Heartbeat> status(participant, kStatusTopic, run, tc);
  std::mutex heard;  // guards actor_version, which the listener fills while the test waits on it
  std::map<uint32_t, uint64_t> actor_version;  // actor id -> highest policy version heard
  std::vector<TrainingMetrics> seen;
  std::atomic<bool> done{false};
  std::thread listener([&] {
    std::vector<Received<TrainingMetrics>> m;
    std::vector<Received<Heartbeat>> h;
    while (!done) {
      (void)metrics.Take(&m, 50ms);  // done is the loop's condition
      status.TakeAvailable(&h);
      for (auto& r : m) seen.push_back(r.message);
      std::lock_guard<std::mutex> lock(heard);
      for (auto& r : h) {
        if (r.message.has_actor()) {
          auto& v = actor_version[r.message.actor().actor_id()];
          v = std::max(v, r.message.actor().policy_version());
        }
      }
      m.clear();
      h.clear();
    }
  });
  // Both actors have reported acting with weights of version >= v.
  auto both_actors_at = [&](uint64_t v) {
    std::lock_guard<std::mutex> lock(heard);
    return actor_version.size() == 2 && std::all_of(actor_version.begin(), actor_version.end(),
                                                    [&](const auto& kv) { return kv.second >= v; });
  };

  const pid_t learner = testing::Spawn({QS_LEARNER_BIN, "--config", (dir / "tiny.pbtxt").string(), "--runs-dir",
                                        (dir / "runs").string(), "--checkpoint-every", "1"},
                                       (dir / "learner.log").string());
  std::vector<pid_t> actors;
  for (int id = 0; id < 2; ++id) {
    actors.push_back(testing::Spawn({QS_ACTOR_BIN, "--run", run, "--actor-id", std::to_string(id), "--envs", "1",
                                     "--domain", std::to_string(domain)},
                                    (dir / ("actor" + std::to_string(id) + ".log")).string()));
  }
  const int status_code = testing::WaitExit(learner, 120s);
  // Until both actors have reported acting with published weights (their heartbeats come every
  // 0.2 s), then stop them as an operator would; the assertions below say which did not.
  for (const auto deadline = std::chrono::steady_clock::now() + 10s;
       !both_actors_at(1) && std::chrono::steady_clock::now() < deadline;) {
    std::this_thread::sleep_for(20ms);
  }
  for (pid_t a : actors) testing::Stop(a);
  done = true;
  listener.join();
  if (status_code == -1) testing::Stop(learner);
  ASSERT_NE(status_code, -1) << "learner did not finish; see " << dir;
  ASSERT_TRUE(WIFEXITED(status_code) && WEXITSTATUS(status_code) == 0) << "learner failed; see " << dir;

  // Three updates were published, in order, each with 64 env steps more.
  ASSERT_GE(seen.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(seen[i].update(), i + 1);
    EXPECT_EQ(seen[i].policy_version(), i + 1);
    EXPECT_EQ(seen[i].env_steps(), static_cast<int64_t>(64 * (i + 1)));
    EXPECT_EQ(seen[i].dropped().bad_shape() + seen[i].dropped().non_finite() + seen[i].dropped().unparsable(), 0u);
  }
  EXPECT_EQ(seen.back().actors_alive(), 2u);
  // Both actors joined and acted with weights the learner published after its first update.
  ASSERT_EQ(actor_version.size(), 2u);
  for (const auto& [id, v] : actor_version) EXPECT_GE(v, 1u) << "actor " << id;
  // The final weights are on disk and load into the run's network.
  const PolicyWeights w = nn::LoadWeightsFile((dir / "runs" / run / "checkpoints" / "weights.pb").string());
  EXPECT_EQ(w.version(), 3u);
  NetworkConfig ncfg;
  ncfg.set_conv1_channels(4);
  ncfg.set_conv2_channels(4);
  ncfg.set_conv3_channels(4);
  ncfg.set_encoder_features(16);
  ncfg.set_action_features(8);
  ncfg.set_lstm_hidden(16);
  ncfg.set_head_hidden(8);
  nn::PolicyNet net(nn::FromProto(ncfg));
  EXPECT_EQ(nn::LoadWeightsProto(w, &net), 3u);
  // And the metrics were written to the run folder too, one line per update.
  std::ifstream jsonl(dir / "runs" / run / "metrics.jsonl");
  int lines = 0;
  for (std::string line; std::getline(jsonl, line);) ++lines;
  EXPECT_EQ(lines, 3);
}

}  // namespace
}  // namespace qs

namespace qs {
namespace {

std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// qs-train supervises: an actor killed with SIGKILL mid-run is restarted and the run completes;
// qs-monitor --once sees the run's metrics.
TEST(TrainOverDdsTest, QsTrainRestartsAKilledActorAndMonitorSeesMetrics) {
  namespace fs = std::filesystem;
  using namespace std::chrono_literals;
  const io::TempDir tmp(::testing::Test::HasFailure);  // kept when the test fails: "see <dir>"
  const fs::path dir(tmp.path());
  const uint32_t domain = TestDomain() + 1;
  const std::string run = "it-supervised-" + std::to_string(getpid());
  testing::KillOnExit cleanup{{"--run " + run + " ", dir.string()}};
  std::string cfg = TinyConfig(run, domain);
  { std::ofstream(dir / "tiny.pbtxt") << cfg; }
  const pid_t train = testing::Spawn({QS_TRAIN_BIN, "--config", (dir / "tiny.pbtxt").string(), "--runs-dir",
                                      (dir / "runs").string(), "--actors", "2", "--envs", "1", "--env-steps", "1280"},
                                     (dir / "train.log").string());
  // The monitor sees metrics once the first update is done.
  const pid_t monitor = testing::Spawn({QS_MONITOR_BIN, "--run", run, "--domain", std::to_string(domain), "--once",
                                        "--timeout", "60"},
                                       (dir / "monitor.log").string());
  // Kill actor 0 as soon as it is up (its log names its pid in qs-train's log line is not needed:
  // find it through /proc by its command line).
  pid_t victim = 0;
  for (int i = 0; i < 200 && victim == 0; ++i) {
    for (const auto& entry : fs::directory_iterator("/proc")) {
      const std::string name = entry.path().filename().string();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      std::string cmd = ReadFile(entry.path() / "cmdline");
      std::replace(cmd.begin(), cmd.end(), '\0', ' ');
      // This test's actor 0 only: other runs (a concurrent CI run, say) may use the same names.
      if (cmd.find("qs-actor") != std::string::npos && cmd.find("--run " + run + " ") != std::string::npos &&
          cmd.find("--actor-id 0 ") != std::string::npos) {
        victim = static_cast<pid_t>(std::stol(name));
      }
    }
    if (victim == 0) std::this_thread::sleep_for(50ms);
  }
  ASSERT_NE(victim, 0) << "actor 0 never started; see " << dir;
  // Kill it mid-run: once the first update is done (it has streamed chunks), before the last.
  for (int i = 0; i < 1200 && ReadFile(dir / "train.log").find("update 1 ") == std::string::npos; ++i) {
    std::this_thread::sleep_for(50ms);
  }
  kill(victim, SIGKILL);
  const int train_status = testing::WaitExit(train, 150s);
  if (train_status == -1) {
    testing::Stop(train);
    testing::KillMatching("--run " + run + " ");  // children left behind
    testing::KillMatching(dir.string());
  }
  const int monitor_status = testing::WaitExit(monitor, 30s);
  if (monitor_status == -1) testing::Stop(monitor);
  const std::string log = ReadFile(dir / "train.log");
  ASSERT_NE(train_status, -1) << "qs-train did not finish: " << log;
  EXPECT_TRUE(WIFEXITED(train_status) && WEXITSTATUS(train_status) == 0) << log;
  EXPECT_NE(log.find("actor 0 (pid " + std::to_string(victim) + ") died (signal 9)"), std::string::npos) << log;
  EXPECT_NE(log.find("restarting"), std::string::npos) << log;
  EXPECT_NE(log.find("update 20 "), std::string::npos) << log;
  ASSERT_NE(monitor_status, -1);
  EXPECT_TRUE(WIFEXITED(monitor_status) && WEXITSTATUS(monitor_status) == 0) << ReadFile(dir / "monitor.log");
  EXPECT_NE(ReadFile(dir / "monitor.log").find("\"topic\": \"qs/metrics\""), std::string::npos);
}

}  // namespace
}  // namespace qs

namespace qs {
namespace {

// SIGTERM after update 2 leaves a checkpoint; --resume continues at the next update from weights
// identical to it, and the actor, which waited meanwhile, keeps streaming.
TEST(TrainOverDdsTest, LearnerResumesFromItsCheckpointAfterSigterm) {
  namespace fs = std::filesystem;
  using namespace std::chrono_literals;
  const io::TempDir tmp(::testing::Test::HasFailure);  // kept when the test fails: "see <dir>"
  const fs::path dir(tmp.path());
  const uint32_t domain = TestDomain() + 2;
  const std::string run = "it-resume-" + std::to_string(getpid());
  testing::KillOnExit cleanup{{"--run " + run + " ", dir.string()}};
  std::string cfg = TinyConfig(run, domain);
  cfg.replace(cfg.find("total_steps: 192"), 16, "total_steps: 6400");
  { std::ofstream(dir / "tiny.pbtxt") << cfg; }

  TransportConfig tc;
  tc.set_domain_id(domain);
  Participant participant(tc, "test");
  Reader<TrainingMetrics> metrics(participant, kMetricsTopic, run, tc);
  Reader<PolicyWeights> weights(participant, kWeightsTopic, run, tc);
  std::vector<Received<TrainingMetrics>> m;
  auto wait_update = [&](uint64_t at_least, std::chrono::seconds timeout) -> TrainingMetrics {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      m.clear();
      (void)metrics.Take(&m, 100ms);  // the loop's conditions decide
      for (const auto& r : m) {
        if (r.message.update() >= at_least) return r.message;
      }
    }
    return TrainingMetrics();
  };

  const std::vector<std::string> learner_args = {QS_LEARNER_BIN, "--config", (dir / "tiny.pbtxt").string(), "--runs-dir",
                                                 (dir / "runs").string(), "--checkpoint-every", "1"};
  pid_t learner = testing::Spawn(learner_args, (dir / "learner.log").string());
  const std::vector<std::string> actor_args = {QS_ACTOR_BIN, "--run", run, "--envs", "2", "--domain",
                                               std::to_string(domain)};
  pid_t actor = testing::Spawn(actor_args, (dir / "actor.log").string());
  ASSERT_GE(wait_update(2, 60s).update(), 2u) << "no second update; see " << dir;
  kill(learner, SIGTERM);
  const int status1 = testing::WaitExit(learner, 30s);
  ASSERT_TRUE(status1 != -1 && WIFEXITED(status1) && WEXITSTATUS(status1) == 0) << "see " << dir;

  // Starting again without --resume must refuse rather than overwrite the run.
  const pid_t refused = testing::Spawn(learner_args, (dir / "refused.log").string());
  const int status2 = testing::WaitExit(refused, 30s);
  EXPECT_TRUE(status2 != -1 && WIFEXITED(status2) && WEXITSTATUS(status2) != 0);

  // The newest checkpoint, as the resumed learner will read it.
  std::string newest;
  for (const auto& e : fs::directory_iterator(dir / "runs" / run / "checkpoints")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("ckpt-", 0) == 0 && e.path().extension() == ".pb" && name > newest) newest = name;
  }
  ASSERT_FALSE(newest.empty());
  const Checkpoint ckpt = ReadCheckpointFile((dir / "runs" / run / "checkpoints" / newest).string());
  const uint64_t v = ckpt.weights().version();
  ASSERT_GE(v, 2u);

  std::vector<std::string> resume_args = learner_args;
  resume_args.push_back("--resume");
  resume_args.push_back("--env-steps");
  resume_args.push_back(std::to_string(64 * (v + 1)));  // exactly one more update
  // No actor while the resumed learner publishes its first weights: weights are keep-last 1, so an
  // update made before this reader takes them would replace the checkpoint's (seen on a loaded
  // machine). The actor comes back once they are checked.
  testing::Stop(actor);
  std::vector<Received<PolicyWeights>> drained;
  weights.TakeAvailable(&drained, 64);
  learner = testing::Spawn(resume_args, (dir / "learner2.log").string());
  // The first weights the resumed learner publishes are the checkpoint's, bit for bit.
  std::vector<Received<PolicyWeights>> w;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (w.empty() && std::chrono::steady_clock::now() < deadline) (void)weights.Take(&w, 100ms);
  ASSERT_FALSE(w.empty());
  EXPECT_EQ(w.front().message.version(), v);
  ASSERT_EQ(w.front().message.parameters_size(), ckpt.weights().parameters_size());
  for (int i = 0; i < ckpt.weights().parameters_size(); ++i) {
    ASSERT_EQ(w.front().message.parameters(i), ckpt.weights().parameters(i)) << i;
  }
  actor = testing::Spawn(actor_args, (dir / "actor2.log").string());
  const TrainingMetrics next = wait_update(v + 1, 60s);
  EXPECT_EQ(next.update(), v + 1);
  EXPECT_EQ(next.policy_version(), v + 1);
  EXPECT_EQ(next.env_steps(), static_cast<int64_t>(64 * (v + 1)));
  const int status3 = testing::WaitExit(learner, 60s);
  EXPECT_TRUE(status3 != -1 && WIFEXITED(status3) && WEXITSTATUS(status3) == 0) << "see " << dir;
  testing::Stop(actor);
}

}  // namespace
}  // namespace qs

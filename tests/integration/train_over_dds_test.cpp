// A learner and two actors, as real processes over loopback DDS, complete three PPO updates.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "common/nn/network_config.h"
#include "common/nn/policy_net.h"
#include "common/nn/weights_io.h"
#include "common/transport/participant.h"
#include "common/transport/reader.h"
#include "proto/metrics.pb.h"
#include "proto/status.pb.h"
#include "tests/integration/process.h"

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
  const fs::path dir = fs::temp_directory_path() / ("qs_it_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const uint32_t domain = TestDomain();
  const std::string run = "it-three-updates";
  { std::ofstream(dir / "tiny.pbtxt") << TinyConfig(run, domain); }

  // The test listens like any subscriber would (qs-monitor does the same).
  TransportConfig tc;
  tc.set_domain_id(domain);
  Participant participant(tc, "test");
  Reader<TrainingMetrics> metrics(participant, kMetricsTopic, run, tc);
  Reader<Heartbeat> status(participant, kStatusTopic, run, tc);
  std::map<uint32_t, uint64_t> actor_version;  // actor id -> highest policy version heard
  std::vector<TrainingMetrics> seen;
  std::atomic<bool> done{false};
  std::thread listener([&] {
    std::vector<Received<TrainingMetrics>> m;
    std::vector<Received<Heartbeat>> h;
    while (!done) {
      metrics.Take(&m, 50ms);
      status.TakeAvailable(&h);
      for (auto& r : m) seen.push_back(r.message);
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
  // Give the actors a moment to report the last version, then stop them as an operator would.
  std::this_thread::sleep_for(600ms);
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
  fs::remove_all(dir);
}

}  // namespace
}  // namespace qs

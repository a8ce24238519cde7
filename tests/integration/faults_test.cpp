// Faults around a real learner and actor over loopback DDS (docs/reliability.md): a slow actor
// whose chunks are for a long-gone policy version, and every actor gone for 30 s.
#include <gtest/gtest.h>

#include <filesystem>

#include "common/config/text_config.h"
#include "common/nn/network_config.h"
#include "common/transport/writer.h"
#include "common/rollout/rollout_chunk.h"
#include "tests/integration/process.h"
#include "tests/integration/run_helpers.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// Made before a test's KillChildrenOnExit, so that its folder outlives the test's processes.
struct TinyRun {
  io::TempDir tmp;
  fs::path dir;
  uint32_t domain;
  std::string run;
  fs::path config;
  TinyRun(const std::string& name, uint32_t offset, int64_t total_steps)
      : dir(tmp.path()), domain(testing::DomainAt(offset)), run(name), config(dir / "tiny.pbtxt") {
    std::ofstream(config) << testing::TinyRunConfig(run, domain, total_steps);
  }
  pid_t Learner() const {
    return testing::Spawn({QS_LEARNER_BIN, "--config", config.string(), "--runs-dir", (dir / "runs").string()},
                          (dir / "learner.log").string());
  }
  pid_t Actor(int id) const {
    return testing::Spawn({QS_ACTOR_BIN, "--run", run, "--actor-id", std::to_string(id), "--envs", "1",
                           "--domain=" + std::to_string(domain)},
                          (dir / ("actor" + std::to_string(id) + ".log")).string());
  }
  std::string Logs() const { return testing::ReadText(dir / "learner.log") + testing::ReadText(dir / "actor0.log"); }
};

// A chunk the learner would accept but for its version: the tiny network's shapes, zeros.
RolloutChunk WellFormedChunk(const RunConfig& cfg, uint32_t actor_id, uint64_t index, uint64_t version) {
  const nn::PolicyNetConfig net = nn::FromProto(cfg.network());
  const int64_t L = cfg.ppo().seq_len();
  RolloutBatch batch;
  batch.Allocate(1, L, L, net.image_size, net.action_vector_size, net.lstm_hidden);
  RolloutChunk c;
  ChunkFromBatchRow(batch, 0, ObsEncodingOf(cfg.transport()), &c);
  c.set_run_id(cfg.run_id());
  c.set_actor_id(actor_id);
  c.set_chunk_index(index);
  c.set_policy_version(version);
  return c;
}

// A slow actor keeps sending chunks made with policy version 0 while the learner is at version
// 2 and beyond (max_policy_lag 1), over ten updates or more: every one is dropped as stale, none
// is trained on (the lag of every batch stays <= 1, and env steps grow by exactly one batch per
// update), and the learner goes on with the real actor until it is stopped.
TEST(FaultsTest, StaleChunksFromASlowActorAreDroppedAndTrainingIsUnaffected) {
  const TinyRun r("faults-stale", 20, 64 * 1000000);
  testing::KillChildrenOnExit children;  // a failed ASSERT leaves no process behind
  RunConfig cfg;
  LoadConfigFile(r.config.string(), &cfg);
  TransportConfig tc;
  tc.set_domain_id(r.domain);
  Participant participant(tc, "test");
  testing::RunListener listener(participant, r.run, tc);
  Writer<RolloutChunk> slow(participant, kRolloutTopic, r.run, "actor-900", tc);

  const pid_t learner = children.Add(r.Learner());
  const pid_t actor = children.Add(r.Actor(0));
  ASSERT_TRUE(listener.WaitForUpdate(2, 60s)) << r.Logs();
  // The slow actor: a version-0 chunk every 50 ms, for 2 s and over at least ten updates.
  const uint64_t first = listener.last_update();
  const auto start = std::chrono::steady_clock::now();
  uint64_t sent = 0;
  while (std::chrono::steady_clock::now() - start < 2s || listener.last_update() < first + 10) {
    ASSERT_LT(std::chrono::steady_clock::now() - start, 120s) << "training stalled: " << r.Logs();
    ASSERT_TRUE(slow.Write(WellFormedChunk(cfg, 900, sent++, 0)));
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_TRUE(slow.WaitForAcks(5s));
  // Two more updates: everything sent has been taken.
  ASSERT_TRUE(listener.WaitForUpdate(listener.last_update() + 2, 60s)) << r.Logs();
  testing::Stop(actor);
  kill(learner, SIGTERM);
  const int status = testing::WaitExit(learner, 30s);
  ASSERT_NE(status, -1) << "learner did not stop: " << r.Logs();
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << r.Logs();

  const std::vector<TrainingMetrics> m = listener.metrics();
  ASSERT_GE(m.size(), first + 12);
  for (size_t i = 0; i < m.size(); ++i) {
    ASSERT_EQ(m[i].update(), i + 1);
    EXPECT_EQ(m[i].env_steps(), static_cast<int64_t>(64 * (i + 1))) << "update " << i + 1;
    // A version-0 chunk trained on at version >= 2 would show as a lag of 2 or more.
    EXPECT_LE(m[i].max_policy_lag(), 1u) << "update " << i + 1;
    EXPECT_LE(m[i].mean_policy_lag(), 1.0f) << "update " << i + 1;
  }
  // Every slow chunk is counted (the real actor may add a few of its own, queued across updates).
  EXPECT_GE(m.back().dropped().stale(), sent);
  EXPECT_GE(sent, 30u);  // 2 s at one per 50 ms and a write
  EXPECT_EQ(m.back().dropped().bad_shape() + m.back().dropped().non_finite() + m.back().dropped().unparsable(), 0u);
  std::cout << "[ figures  ] " << sent << " stale chunks sent over updates " << first << ".." << m.back().update()
            << "; dropped.stale = " << m.back().dropped().stale() << "\n";
}

// Every actor stops for 30 s: the learner waits on its DDS waitsets (under 5 % of one core over
// the window, no update), and trains on to its budget once an actor is back.
TEST(FaultsTest, LearnerIdlesWithoutActorsAndContinuesWhenTheyReturn) {
  constexpr int kUpdates = 6;
  const TinyRun r("faults-idle", 21, 64 * kUpdates);
  testing::KillChildrenOnExit children;  // a failed ASSERT leaves no process behind
  TransportConfig tc;
  tc.set_domain_id(r.domain);
  Participant participant(tc, "test");
  testing::RunListener listener(participant, r.run, tc);

  const pid_t learner = children.Add(r.Learner());
  pid_t actor = children.Add(r.Actor(0));
  ASSERT_TRUE(listener.WaitForUpdate(2, 60s)) << r.Logs();
  testing::Stop(actor);
  std::this_thread::sleep_for(2s);  // chunks still queued are taken; the learner then has none
  const uint64_t update_before = listener.last_update();
  const double cpu0 = testing::CpuSeconds(learner);
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(30s);
  const double cpu = testing::CpuSeconds(learner) - cpu0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(testing::Running(learner)) << r.Logs();
  EXPECT_LT(cpu / wall, 0.05) << cpu << " CPU s over " << wall << " s";
  std::cout << "[ figures  ] learner idle: " << cpu << " CPU s over " << wall << " s = " << 100 * cpu / wall
            << " % of one core\n";
  EXPECT_EQ(listener.last_update(), update_before) << "an update without actors";
  EXPECT_LT(update_before, static_cast<uint64_t>(kUpdates));

  actor = children.Add(r.Actor(0));  // the operator starts it again, same id
  const int status = testing::WaitExit(learner, 120s);
  testing::Stop(actor);
  ASSERT_NE(status, -1) << "learner did not finish after the actor returned: " << r.Logs();
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << r.Logs();
  const std::vector<TrainingMetrics> m = listener.metrics();
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.back().update(), static_cast<uint64_t>(kUpdates));
  EXPECT_EQ(m.back().env_steps(), 64 * kUpdates);
}

// The Cyclone DDS teardown hang (docs/reliability.md): one actor killed with SIGKILL while the
// other keeps sending, then SIGTERM to the learner. Before Participant::StopReceiving, the
// learner's dds_delete of a reader waited for ever here (6 of 6 tries with SIGTERM within 10 s
// of the kill) and only ExitAfter's 5 s bound ended the process; now the teardown finishes.
TEST(FaultsTest, LearnerTearsDownPromptlyWhileAnActorIsKilledAndAnotherStillSends) {
  const TinyRun r("faults-teardown", 24, 64 * 100000);
  testing::KillChildrenOnExit children;
  TransportConfig tc;
  tc.set_domain_id(r.domain);
  Participant participant(tc, "test");
  testing::RunListener listener(participant, r.run, tc);
  const pid_t learner = children.Add(r.Learner());
  const pid_t killed = children.Add(r.Actor(0));
  children.Add(r.Actor(1));
  ASSERT_TRUE(listener.WaitForUpdate(2, 60s)) << r.Logs();
  kill(killed, SIGKILL);
  kill(learner, SIGTERM);
  const int status = testing::WaitExit(learner, 30s);
  ASSERT_NE(status, -1) << "learner did not exit: " << r.Logs();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << r.Logs();
  const std::string log = testing::ReadText(r.dir / "learner.log");
  EXPECT_EQ(log.find("DDS teardown did not finish"), std::string::npos) << log;
}

}  // namespace
}  // namespace qs

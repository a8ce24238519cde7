// kill -9 of the learner in the middle of a PPO update, with an actor streaming: the newest
// checkpoint is intact and loads, --resume continues from it, the actor that waited streams
// again, and (read back from the rollout store) no chunk key (actor, env, chunk_index) from
// before the crash is accepted twice.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "learner/checkpoint_store.h"
#include "learner/replay/rollout_files.h"
#include "tests/integration/process.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

uint32_t CrashDomain() { return 20 + static_cast<uint32_t>((getpid() % 200 + 12) % 211); }

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

using ChunkKey = std::tuple<uint32_t, uint32_t, uint64_t>;

// Chunk keys in a set of rollout files, with how often each appears.
std::map<ChunkKey, int> Keys(const std::vector<std::string>& files) {
  std::map<ChunkKey, int> keys;
  RolloutRecord rec;
  for (const auto& f : files) {
    RolloutFileReader r(f);
    while (r.Next(&rec)) {
      if (rec.has_chunk()) ++keys[{rec.chunk().actor_id(), rec.chunk().env_id(), rec.chunk().chunk_index()}];
    }
  }
  return keys;
}

TEST(LearnerCrashTest, KilledMidUpdateItResumesFromAnIntactCheckpointAndNoChunkIsAcceptedTwice) {
  const io::TempDir tmp;
  const fs::path dir(tmp.path());
  const uint32_t domain = CrashDomain();
  const std::string run = "it-crash", D = std::to_string(domain);
  testing::KillChildrenOnExit children;
  // 8 epochs stretch the update to a few hundred ms on two loaded cores: a window to kill in.
  { std::ofstream(dir / "tiny.pbtxt")
        << "run_id: \"" << run << "\"\n"
        << "scenario { preset: \"multi-room\" }\nenv { max_steps: 20 }\n"
        << "network { conv1_channels: 4 conv2_channels: 4 conv3_channels: 4 encoder_features: 16 "
           "action_features: 8 lstm_hidden: 16 head_hidden: 8 }\n"
        << "ppo { n_envs: 2 n_steps: 32 seq_len: 16 minibatch_size: 32 n_epochs: 8 total_steps: 6400 }\n"
        << "transport { domain_id: " << domain << " heartbeat_period_s: 0.2 }\n"; }
  const fs::path runs = dir / "runs", log1 = dir / "learner.log";
  const std::vector<std::string> args = {QS_LEARNER_BIN, "--config", (dir / "tiny.pbtxt").string(), "--runs-dir",
                                         runs.string(), "--checkpoint-every", "1"};
  const pid_t learner = children.Add(testing::Spawn(args, log1.string()));
  const pid_t actor = children.Add(testing::Spawn({QS_ACTOR_BIN, "--run", run, "--envs", "2", "--domain=" + D}, (dir / "actor.log").string()));

  // Kill it as soon as update 3 begins (the learner logs "update 3: training on ..." right before
  // PpoUpdater::Update): checkpoints 1 and 2 exist, update 3 is half done.
  const int k = 3;
  const std::string begins = "update " + std::to_string(k) + ": training on";
  bool seen = false;
  for (const auto deadline = std::chrono::steady_clock::now() + 90s; !seen && std::chrono::steady_clock::now() < deadline;) {
    seen = ReadText(log1).find(begins) != std::string::npos;
    if (!seen) std::this_thread::sleep_for(2ms);
  }
  ASSERT_TRUE(seen) << ReadText(log1);
  kill(learner, SIGKILL);
  const int status = testing::WaitExit(learner, 10s);
  ASSERT_TRUE(status != -1 && WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  const std::string crashed_log = ReadText(log1);
  ASSERT_EQ(crashed_log.find("update " + std::to_string(k) + " v"), std::string::npos)
      << "update " << k << " finished before the kill landed: not a kill mid-update\n" << crashed_log;

  // The newest checkpoint is intact, is update k-1's, and loads into the run's network.
  CheckpointStore store((runs / run / "checkpoints").string(), 5);
  std::vector<std::string> skipped;
  const auto loaded = store.LoadLatest(nullptr, &skipped);
  ASSERT_TRUE(loaded.has_value());
  EXPECT_TRUE(skipped.empty());
  EXPECT_EQ(loaded->checkpoint.policy_version(), static_cast<uint64_t>(k - 1));
  EXPECT_EQ(loaded->checkpoint.update_count(), k - 1);
  for (const auto& e : fs::directory_iterator(runs / run / "checkpoints")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("ckpt-", 0) == 0 && e.path().extension() == ".pb") EXPECT_NO_THROW(ReadCheckpointFile(e.path().string())) << name;
  }
  // What the killed learner had recorded: an unfinished file, readable to its last record.
  const auto before_files = ListRolloutFiles({(runs / run / "rollouts").string()});
  ASSERT_EQ(before_files.size(), 1u);
  EXPECT_TRUE(IsUnfinishedRolloutFile(before_files[0])) << before_files[0];
  const auto before = Keys(before_files);
  // Updates 1..k-1 trained on 4 chunks each, and update k's 4 were accepted before the kill.
  EXPECT_EQ(before.size(), static_cast<size_t>(4 * k));

  // --resume: one more update (the k-th again, from checkpoint k-1), with chunks from the actor
  // that has been waiting since its learner vanished.
  std::vector<std::string> resume = args;
  for (const char* a : {"--resume", "--env-steps"}) resume.push_back(a);
  resume.push_back(std::to_string(64 * k));
  const pid_t learner2 = children.Add(testing::Spawn(resume, (dir / "learner2.log").string()));
  const int status2 = testing::WaitExit(learner2, 90s);
  testing::Stop(actor);
  const std::string log2 = ReadText(dir / "learner2.log");
  ASSERT_TRUE(status2 != -1 && WIFEXITED(status2) && WEXITSTATUS(status2) == 0) << log2;
  EXPECT_NE(log2.find("resumed from"), std::string::npos) << log2;
  EXPECT_NE(log2.find("update " + std::to_string(k) + " v" + std::to_string(k) + ": " + std::to_string(64 * k) + " env steps"),
            std::string::npos)
      << log2;
  // The resumed update's 4 chunks can only have come from the actor, which kept its process and
  // its chunk counters across the crash (it need not have noticed: DDS drops the dead reader
  // only when its lease ends, and by then the new one may have matched).

  // Every chunk accepted after the resume is new: no key from before the crash comes back, none
  // appears twice, and per (actor, env) the indices continue past the ones before the crash.
  const auto all_files = ListRolloutFiles({(runs / run / "rollouts").string()});
  ASSERT_GT(all_files.size(), 1u);
  std::vector<std::string> after_files;
  for (const auto& f : all_files)
    if (f != before_files[0]) after_files.push_back(f);
  const auto after = Keys(after_files);
  EXPECT_EQ(after.size(), 4u);
  std::map<std::pair<uint32_t, uint32_t>, uint64_t> last_before;
  for (const auto& [key, n] : before) {
    EXPECT_EQ(n, 1);
    auto& m = last_before[{std::get<0>(key), std::get<1>(key)}];
    m = std::max(m, std::get<2>(key));
  }
  for (const auto& [key, n] : after) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(before.count(key), 0u) << "chunk " << std::get<0>(key) << "/" << std::get<1>(key) << "/" << std::get<2>(key)
                                     << " accepted before the crash and again after it";
    const uint64_t before_max = last_before[{std::get<0>(key), std::get<1>(key)}];
    EXPECT_GT(std::get<2>(key), before_max);
  }
}

}  // namespace
}  // namespace qs

// Two runs on one DDS domain at once, over loopback: learner A with actor 3 and learner B with
// actor 7, their networks initialised from different seeds. The run id is the DDS partition
// (docs/design.md §1), so nothing of one run reaches the other: neither learner counts a chunk of
// the wrong run (dropped.wrong_run stays 0), each trains only on its own actor's chunks and counts
// only it alive, and each actor acts only with its own learner's weights, told apart by content
// (CRC-32C of the parameters, against the learner's initial network and its checkpoints).
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "common/io/crc32c.h"
#include "common/nn/network_config.h"
#include "common/nn/policy_net.h"
#include "learner/checkpoint_store.h"
#include "tests/integration/process.h"
#include "tests/integration/run_helpers.h"
#include "tests/integration/service_logs.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr size_t kUpdates = 4;  // each run does at least this many while the other runs too

struct TestRun {
  std::string id;
  uint64_t init_seed;
  uint32_t actor_id;
  fs::path dir() const { return fs::path("runs") / id; }
};

uint32_t Crc(const float* p, size_t n) { return crc32c::Value(p, n * sizeof(float)); }

// Policy version -> CRC-32C of the weights run published: version 0 is the network as
// initialised from its seed (computed here as the learner does), later ones from its checkpoints.
std::map<uint64_t, uint32_t> PublishedWeights(const fs::path& run_dir, const std::string& config_text, uint64_t seed) {
  std::map<uint64_t, uint32_t> out;
  RunConfig cfg;
  EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(config_text, &cfg));
  cfg.mutable_network()->set_init_seed(seed);
  const nn::PolicyNet net(nn::FromProto(cfg.network()));
  out[0] = Crc(net.params(), static_cast<size_t>(net.num_params()));
  for (const auto& e : fs::directory_iterator(run_dir / "checkpoints")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("ckpt-", 0) != 0 || e.path().extension() != ".pb") continue;
    const Checkpoint ckpt = ReadCheckpointFile(e.path().string());
    const auto& p = ckpt.weights().parameters();
    out[ckpt.weights().version()] = Crc(p.data(), static_cast<size_t>(p.size()));
  }
  return out;
}

TEST(RunIsolationTest, TwoRunsOnOneDomainNeverSeeEachOther) {
  const io::TempDir tmp(::testing::Test::HasFailure);  // kept when the test fails: "see <dir>"
  const fs::path dir(tmp.path());
  const uint32_t domain = testing::DomainAt(30);  // offsets 30..39: this suite's
  const std::string pid = std::to_string(getpid());
  const TestRun runs[2] = {{"iso-a-" + pid, 1, 3}, {"iso-b-" + pid, 2, 7}};
  testing::KillChildrenOnExit children;

  // Both runs at once, on the same domain: two learners, then one actor each.
  std::vector<pid_t> learners, actors;
  std::vector<std::string> configs;
  for (const TestRun& r : runs) {
    configs.push_back(testing::TinyRunConfig(r.id, domain, 64 * 100000));
    { std::ofstream(dir / (r.id + ".pbtxt")) << configs.back(); }
    learners.push_back(children.Add(
        testing::Spawn({QS_LEARNER_BIN, "--config", (dir / (r.id + ".pbtxt")).string(), "--set",
                        "network.init_seed=" + std::to_string(r.init_seed), "--runs-dir", (dir / "runs").string(),
                        "--checkpoint-every", "1", "--keep-checkpoints", "100", "--log-level", "debug"},
                       (dir / (r.id + "-learner.log")).string())));
  }
  for (const TestRun& r : runs) {
    actors.push_back(
        children.Add(testing::Spawn({QS_ACTOR_BIN, "--run", r.id, "--actor-id", std::to_string(r.actor_id), "--envs",
                                     "1", "--domain", std::to_string(domain), "--log-level", "debug"},
                                    (dir / (r.id + "-actor.log")).string())));
  }
  // Neither learner stops by itself: once both have done kUpdates updates, both ran at once.
  const auto deadline = std::chrono::steady_clock::now() + 90s;
  auto updates = [&](int i) { return testing::ReadLines((dir / runs[i].dir() / "metrics.jsonl").string()).size(); };
  while ((updates(0) < kUpdates || updates(1) < kUpdates) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_GE(updates(0), kUpdates) << "run a did not train alongside run b; see " << dir;
  ASSERT_GE(updates(1), kUpdates) << "run b did not train alongside run a; see " << dir;
  // SIGTERM: each learner checkpoints its last weights and exits 0.
  for (pid_t l : learners) kill(l, SIGTERM);
  int status[2];
  for (int i = 0; i < 2; ++i) status[i] = testing::WaitExit(learners[i], 30s);
  for (pid_t a : actors) testing::Stop(a);
  for (int i = 0; i < 2; ++i) {
    if (status[i] == -1) testing::Stop(learners[i]);
    ASSERT_NE(status[i], -1) << runs[i].id << ": learner did not stop on SIGTERM; see " << dir;
    ASSERT_TRUE(WIFEXITED(status[i]) && WEXITSTATUS(status[i]) == 0) << runs[i].id << ": learner failed; see " << dir;
  }

  std::map<uint64_t, uint32_t> weights[2];
  for (int i = 0; i < 2; ++i) weights[i] = PublishedWeights(dir / runs[i].dir(), configs[i], runs[i].init_seed);
  // The test can tell the runs' weights apart at every version both published.
  for (const auto& [v, crc] : weights[0]) {
    if (weights[1].count(v)) {
      ASSERT_NE(crc, weights[1].at(v)) << "both runs published the same weights v" << v;
    }
  }

  for (int i = 0; i < 2; ++i) {
    const TestRun& r = runs[i];
    const TestRun& other = runs[1 - i];
    SCOPED_TRACE(r.id);
    // Metrics: every update, no chunk of another run, never more than one actor alive (its own;
    // at the first update its first heartbeat may not have been taken yet), one at the end.
    const auto lines = testing::ReadLines((dir / r.dir() / "metrics.jsonl").string());
    ASSERT_GE(lines.size(), kUpdates) << "see " << dir;
    for (const std::string& line : lines) {
      EXPECT_EQ(testing::JsonNumber(line, "wrong_run"), 0u) << line;
      EXPECT_LE(testing::JsonNumber(line, "actors_alive").value_or(99), 1u) << line;
    }
    EXPECT_EQ(testing::JsonNumber(lines.back(), "actors_alive"), 1u) << lines.back();
    // Batches: only its own actor's chunks.
    int batches = 0;
    for (const std::string& line : testing::ReadLines((dir / (r.id + "-learner.log")).string())) {
      const auto b = testing::ParseBatchLine(line);
      if (!b) continue;
      ++batches;
      EXPECT_EQ(b->actors.size(), 1u) << line;
      EXPECT_EQ(b->actors.count(r.actor_id), 1u) << line;
      EXPECT_EQ(b->actors.count(other.actor_id), 0u) << line;
    }
    EXPECT_EQ(static_cast<size_t>(batches), lines.size()) << "a debug batch line per update; see " << dir;
    // Weights: every version the actor acted with is its own learner's, bit for bit.
    int acted = 0;
    for (const std::string& line : testing::ReadLines((dir / (r.id + "-actor.log")).string())) {
      const auto a = testing::ParseActingLine(line);
      if (!a) continue;
      ++acted;
      ASSERT_EQ(weights[i].count(a->version), 1u)
          << "actor acted with v" << a->version << ", which its learner never saved";
      EXPECT_EQ(a->crc, weights[i].at(a->version)) << line;
      if (weights[1 - i].count(a->version)) {
        EXPECT_NE(a->crc, weights[1 - i].at(a->version)) << line;
      }
    }
    EXPECT_GE(acted, 2) << "the actor should have acted with v0 and at least one trained version; see " << dir;
    std::printf("[ isolation ] %s: %zu updates, actor %u acted with %d weight versions, all its learner's\n",
                r.id.c_str(), lines.size(), r.actor_id, acted);
  }
}

}  // namespace
}  // namespace qs

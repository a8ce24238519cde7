// Three hosts on one machine (tests/integration/netns.h): qs-learner in one network namespace and
// one qs-actor in each of two others, DDS across the veth LAN with the multihost profile (unicast
// peers, no multicast), as docs/multihost.md tells an operator to run them. Both actors' chunks
// are trained on; then one actor's link is cut for 10 s: training goes on with the other actor;
// once the link is back, the cut actor acts with weights published after the cut and its chunks
// are trained on again. Everything is observed from outside: the learner's debug log (which
// actor's chunks each update trained on), its metrics.jsonl and the actor's debug log.
// Needs root (ip netns); skips otherwise.
#include "deploy/apps/bench/netns_lan.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <thread>

#include "tests/integration/learner_progress.h"
#include "tests/integration/process.h"
#include "tests/integration/run_helpers.h"
#include "tests/integration/service_logs.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

TEST(NetnsTest, ThreeHostsTrainAndACutActorRejoins) {
  std::string why;
  const auto lan = NetnsLan::Create(NetnsPrefix("cut"), 3, &why);
  if (!lan) GTEST_SKIP() << "three-namespace test skipped: " << why;
  const io::TempDir tmp(::testing::Test::HasFailure);  // kept when the test fails: "see <dir>"
  const fs::path dir(tmp.path());
  const std::string run = "it-netns-" + std::to_string(getpid());
  // Declared after lan, so destroyed first: the test's own processes, then the namespaces.
  testing::KillChildrenOnExit children;
  // The LAN is a network of its own: no other test shares it, any domain will do.
  { std::ofstream(dir / "tiny.pbtxt") << testing::TinyRunConfig(run, 0, 64 * 100000); }

  // Every host: the multihost profile bound to the host's eth0, the learner as peer, --peers the rest.
  const std::vector<std::string> env = {"QS_DDS_INTERFACE=eth0", "QS_DDS_LEARNER_HOST=" + lan->address(0)};
  const pid_t learner = children.Add(testing::Spawn(
      lan->Command(0, env,
                   {QS_LEARNER_BIN, "--config", (dir / "tiny.pbtxt").string(), "--runs-dir", (dir / "runs").string(),
                    "--profile", "multihost", "--peers", lan->peers_of(0), "--log-level", "debug"}),
      (dir / "learner.log").string()));
  std::vector<pid_t> actors;
  for (int id = 0; id < 2; ++id) {
    const int host = id + 1;
    actors.push_back(children.Add(
        testing::Spawn(lan->Command(host, env,
                                    {QS_ACTOR_BIN, "--run", run, "--actor-id", std::to_string(id), "--envs", "1",
                                     "--profile", "multihost", "--peers", lan->peers_of(host), "--log-level", "debug"}),
                       (dir / ("actor" + std::to_string(id) + ".log")).string())));
  }
  testing::LearnerProgress progress((dir / "learner.log").string());

  // 1. Three updates, both actors' chunks among them.
  ASSERT_TRUE(
      progress.Until(90s, [&] { return progress.last_update() >= 3 && progress.AnyFrom(0) && progress.AnyFrom(1); }))
      << "no three updates with chunks of both actors across the namespaces; see " << dir;

  // 2. Actor 1's link down for 10 s, as if its cable were pulled.
  const uint64_t version_at_cut = progress.version;
  const auto t_down = Clock::now();
  ASSERT_TRUE(lan->SetLink(2, false));
  progress.Until(10s, [] { return false; });
  ASSERT_TRUE(lan->SetLink(2, true));
  const auto t_up = Clock::now();
  const uint64_t version_at_up = progress.version;
  size_t updates_during_cut = 0, cut_off_batches = 0;
  for (const auto& [b, t] : progress.batches) {
    if (t <= t_down || t >= t_up) continue;
    ++updates_during_cut;
    // Actor 1 acted with v <= version_at_cut + 1 (weights in flight) when its link went down.
    // Chunks of those may still be in the learner's queue, but once the learner is at
    // version_at_cut + 3 the lag filter (max_policy_lag 1) takes none of them: a chunk of actor 1
    // in such a batch would have come through the link that was down.
    const auto before = progress.versions.find(b.update - 1);
    if (before != progress.versions.end() && before->second >= version_at_cut + 3) {
      ++cut_off_batches;
      EXPECT_EQ(b.actors.count(1), 0u) << "update " << b.update << " trained on chunks of the cut-off actor";
    }
  }
  EXPECT_GE(updates_during_cut, 2u) << "training did not go on without actor 1; see " << dir;
  EXPECT_GE(cut_off_batches, 1u) << "too few updates during the cut to see actor 1 missing; see " << dir;

  // 3. Actor 1 back: an update trains on its chunks made with weights published while it was
  //    cut off or after (newer than what the learner had when the link came back).
  Clock::time_point t_rejoined;
  uint64_t rejoin_update = 0;
  const bool rejoined = progress.Until(60s, [&] {
    for (const auto& [b, t] : progress.batches) {
      const auto it = b.actors.find(1);
      if (t > t_up && it != b.actors.end() && it->second.max_version >= version_at_up) {
        t_rejoined = t;
        rejoin_update = b.update;
        return true;
      }
    }
    return false;
  });
  ASSERT_TRUE(rejoined) << "actor 1's chunks were not trained on again within 60 s of its link coming back; see "
                        << dir;
  // Its own log agrees: it acted with those weights.
  bool latest_weights = false;
  for (const std::string& line : testing::ReadLines((dir / "actor1.log").string())) {
    const auto a = testing::ParseActingLine(line);
    latest_weights |= a && a->version >= version_at_up;
  }
  EXPECT_TRUE(latest_weights) << "actor 1 never logged acting with weights v" << version_at_up << " or newer";
  // Its heartbeats re-match on their own topic, independently of its chunks, and may come a
  // heartbeat period or more after its first chunk: until an update after the rejoin counts both
  // actors alive again (what the metrics check below asserts), for at most 30 s.
  const fs::path metrics_file = dir / "runs" / run / "metrics.jsonl";
  progress.Until(30s, [&] {
    const auto lines = testing::ReadLines(metrics_file.string());
    if (lines.empty()) return false;
    return testing::JsonNumber(lines.back(), "update").value_or(0) > rejoin_update &&
           testing::JsonNumber(lines.back(), "actors_alive") == 2u;
  });

  // 4. Stop as an operator would: the learner checkpoints and exits 0.
  kill(learner, SIGTERM);
  const int learner_status = testing::WaitExit(learner, 30s);
  for (pid_t a : actors) testing::Stop(a);
  ASSERT_NE(learner_status, -1) << "learner did not stop on SIGTERM; see " << dir;
  EXPECT_TRUE(WIFEXITED(learner_status) && WEXITSTATUS(learner_status) == 0) << "see " << dir;

  // Metrics: nothing malformed or foreign; while actor 1 was cut off long enough for its
  // heartbeats to lapse (5 s lease) the learner counted one actor alive, and two again after.
  std::map<uint64_t, std::string> metrics;  // update -> its metrics.jsonl line
  for (const std::string& line : testing::ReadLines(metrics_file.string())) {
    metrics[testing::JsonNumber(line, "update").value_or(0)] = line;
    for (const char* key : {"unparsable", "wrong_run", "bad_shape", "non_finite", "bad_value"}) {
      EXPECT_EQ(testing::JsonNumber(line, key).value_or(1), 0u) << key << " in " << line;
    }
  }
  for (const auto& [b, t] : progress.batches) {
    if (t > t_down + 6500ms && t < t_up && metrics.count(b.update)) {
      EXPECT_EQ(testing::JsonNumber(metrics[b.update], "actors_alive"), 1u) << metrics[b.update];
    }
  }
  ASSERT_FALSE(metrics.empty());
  EXPECT_EQ(testing::JsonNumber(metrics.rbegin()->second, "actors_alive"), 2u) << metrics.rbegin()->second;

  // The figures docs/multihost.md quotes.
  const std::string& last = metrics.rbegin()->second;
  std::printf(
      "[ netns ] cut at v%lu, back at v%lu: %zu updates during the 10 s cut; actor 1 trained on again %.1f s "
      "after its link came back (update %lu); at the end: %lu updates, dropped stale %lu, lost %lu\n",
      static_cast<unsigned long>(version_at_cut), static_cast<unsigned long>(version_at_up), updates_during_cut,
      Seconds(t_rejoined - t_up), static_cast<unsigned long>(rejoin_update),
      static_cast<unsigned long>(metrics.rbegin()->first),
      static_cast<unsigned long>(testing::JsonNumber(last, "stale").value_or(0)),
      static_cast<unsigned long>(testing::JsonNumber(last, "lost").value_or(0)));
  RecordProperty("updates_during_cut", static_cast<int>(updates_during_cut));
  RecordProperty("rejoin_ms", static_cast<int>(Seconds(t_rejoined - t_up) * 1000));
}

}  // namespace
}  // namespace qs

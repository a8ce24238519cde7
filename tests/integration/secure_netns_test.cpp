// DDS Security across three namespace hosts (tests/integration/netns.h), with real processes, as
// docs/multihost.md and docs/reliability.md ("Security") describe it: qs-learner on host 0, one
// qs-actor on each of hosts 1 and 2, all secured with one keystore of qs-keys; intruders run on
// host 2 (security_probe). What is checked:
//   1. a plain run (the reference): the capture on the learner's eth0 sees chunk and weights
//      bytes in the clear, and the outsider's probe reads the run, so both can see what they look for;
//   2. the secured run trains with both actors' chunks;
//   3. a participant without credentials, and one with a valid identity of another CA (a
//      stranger's keystore), each flooding every topic it can open with garbage and reading every
//      one, match nothing and receive nothing, while a monitor identity on the same host receives
//      the metrics; the learner counts nothing unparsable or rejected (nothing arrived);
//   4. access control: an actor identity cannot write qs/weights (but can write qs/status), a
//      monitor identity can write no topic;
//   5. on the secured wire neither the chunk nor the weights patterns appear, while the
//      certificates of the handshake (plaintext by design) do, and MBs of the actors' data crossed;
//   6. actor 1's link cut for 10 s: training goes on, and its chunks are trained on again after
//      re-authentication;
//   7. SIGTERM: the learner checkpoints and exits 0; --resume continues the secured run.
// Needs root (ip netns, AF_PACKET); skips otherwise.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "tests/integration/learner_progress.h"
#include "deploy/apps/bench/netns_lan.h"
#include "tests/integration/packet_capture.h"
#include "tests/integration/process.h"
#include "tests/integration/run_helpers.h"
#include "tests/integration/service_logs.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// Bytes that only a RolloutChunk carries: its header fields obs_channels 3, obs_size 84 and
// action_vector_size 9 (protobuf tags 7, 8, 9: 0x38 03 0x40 54 0x48 09). And a tensor name that
// only a PolicyWeights message carries (its layout).
const std::string kChunkPattern("\x38\x03\x40\x54\x48\x09", 6);
const std::string kWeightsPattern = "action.fc.weight";
// The handshake sends each participant's certificate (PEM) in the clear, by design.
const std::string kCertificatePattern = "-----BEGIN CERTIFICATE-----";

class SecureRun {
 public:
  SecureRun(const NetnsLan& lan, fs::path dir, std::string run, std::string keystore)
      : lan_(lan), dir_(std::move(dir)), run_(std::move(run)), keystore_(std::move(keystore)),
        env_{"QS_DDS_INTERFACE=eth0", "QS_DDS_LEARNER_HOST=" + lan.address(0)} {
    std::ofstream(dir_ / (run_ + ".pbtxt")) << testing::TinyRunConfig(run_, 0, 64 * 100000);
  }

  std::vector<std::string> Security(const std::string& identity) const {
    if (keystore_.empty()) return {};
    return {"--keystore", keystore_, "--identity", identity};
  }
  pid_t StartLearner(bool resume) {
    std::vector<std::string> argv = {QS_LEARNER_BIN, "--config", (dir_ / (run_ + ".pbtxt")).string(), "--runs-dir",
                                     (dir_ / "runs").string(), "--profile", "multihost", "--peers", lan_.peers_of(0),
                                     "--log-level", "debug", "--checkpoint-every", "1"};
    if (resume) argv.push_back("--resume");
    for (const auto& a : Security("learner")) argv.push_back(a);
    return learner_ = children.Add(testing::Spawn(lan_.Command(0, env_, argv), learner_log()));
  }
  pid_t StartActor(int id) {
    const int host = id + 1;
    std::vector<std::string> argv = {QS_ACTOR_BIN, "--run", run_, "--actor-id", std::to_string(id), "--envs", "1",
                                     "--profile", "multihost", "--peers", lan_.peers_of(host), "--log-level", "debug"};
    for (const auto& a : Security("actor-" + std::to_string(id))) argv.push_back(a);
    return children.Add(testing::Spawn(lan_.Command(host, env_, argv), log("actor" + std::to_string(id))));
  }
  // A security_probe on host 2 with the given arguments, its output in *out; its exit code.
  int Probe(const std::vector<std::string>& args, const std::string& identity, std::string* out) const {
    return RunToCompletion(ProbeCommand(args, identity), out);
  }
  // The command of such a probe (no identity: an outsider without credentials).
  std::vector<std::string> ProbeCommand(const std::vector<std::string>& args, const std::string& identity) const {
    std::vector<std::string> argv = {QS_SECURITY_PROBE_BIN};
    argv.insert(argv.end(), args.begin(), args.end());
    for (const std::string& a : {std::string("--run"), run_, std::string("--profile"), std::string("multihost"),
                                 std::string("--peers"), lan_.peers_of(2)}) {
      argv.push_back(a);
    }
    if (!identity.empty()) {
      for (const auto& a : Security(identity)) argv.push_back(a);
    }
    return lan_.Command(2, env_, argv);
  }
  std::string learner_log() const { return log("learner"); }
  std::string log(const std::string& name) const { return (dir_ / (run_ + "-" + name + ".log")).string(); }
  std::string metrics() const { return (dir_ / "runs" / run_ / "metrics.jsonl").string(); }
  pid_t learner() const { return learner_; }
  const std::string& run() const { return run_; }

  testing::KillChildrenOnExit children;

 private:
  const NetnsLan& lan_;
  fs::path dir_;
  std::string run_, keystore_;
  std::vector<std::string> env_;
  pid_t learner_ = -1;
};

TEST(SecureNetnsTest, OnlyTheRunsIdentitiesGetInAndTheWireIsEncrypted) {
  std::string why;
  const auto lan = NetnsLan::Create(NetnsPrefix("sec"), 3, &why);
  if (!lan) GTEST_SKIP() << "secure namespace test skipped: " << why;
  const io::TempDir tmp(::testing::Test::HasFailure);
  const fs::path dir(tmp.path());
  const std::string run = "it-sec-" + std::to_string(getpid());

  // 1. A plain run first: what the capture sees without security.
  {
    SecureRun plain(*lan, dir, run + "-plain", "");
    testing::PacketCapture capture(lan->name(0));
    ASSERT_TRUE(capture.ok()) << capture.error();
    plain.StartLearner(false);
    plain.StartActor(0);
    testing::LearnerProgress progress(plain.learner_log());
    ASSERT_TRUE(progress.Until(90s, [&] { return progress.last_update() >= 2; })) << "plain run; see " << dir;
    // The probe that finds nothing of the secured run below finds this one.
    std::string sniffed;
    ASSERT_EQ(plain.Probe({"sniff", "--seconds", "4"}, "", &sniffed), 0) << sniffed;
    int writers = 0;
    unsigned long long received = 0;
    ASSERT_EQ(std::sscanf(sniffed.c_str(), "matched_writers %d received %llu", &writers, &received), 2) << sniffed;
    EXPECT_GE(writers, 1) << sniffed;
    EXPECT_GT(received, 0u) << sniffed;
    testing::Stop(plain.learner());
    EXPECT_GT(capture.frames_containing(kChunkPattern), 0u) << "the capture saw no chunk header in the clear";
    EXPECT_GT(capture.frames_containing(kWeightsPattern), 0u) << "the capture saw no weights in the clear";
  }

  // 2. The secured run: one keystore, every process its own identity.
  const std::string keystore = (dir / "keystore").string();
  std::string out;
  ASSERT_EQ(RunToCompletion({QS_KEYS_BIN, "run", keystore, "--actors", "2", "--run", run}, &out), 0) << out;
  SecureRun secured(*lan, dir, run, keystore);
  auto capture = std::make_unique<testing::PacketCapture>(lan->name(0));
  ASSERT_TRUE(capture->ok()) << capture->error();
  secured.StartLearner(false);
  secured.StartActor(0);
  secured.StartActor(1);
  testing::LearnerProgress progress(secured.learner_log());
  ASSERT_TRUE(
      progress.Until(90s, [&] { return progress.last_update() >= 3 && progress.AnyFrom(0) && progress.AnyFrom(1); }))
      << "the secured run did not train on both actors' chunks; see " << dir;

  // 3. An outsider floods every topic and reads every topic, and so does the "learner" of a
  //    stranger's keystore (valid certificate and signed permissions, but of another CA), while
  //    a monitor identity on the same host listens.
  const std::string foreign = (dir / "foreign").string();
  ASSERT_EQ(RunToCompletion({QS_KEYS_BIN, "init", foreign, "--run", run}, &out), 0) << out;
  ASSERT_EQ(RunToCompletion({QS_KEYS_BIN, "add", foreign, "learner"}, &out), 0) << out;
  const std::vector<std::string> foreign_learner = {"--keystore", foreign, "--identity", "learner"};
  std::vector<std::pair<std::string, pid_t>> intruders;  // log name, pid
  for (const char* mode : {"flood", "sniff"}) {
    intruders.emplace_back(mode, secured.children.Add(testing::Spawn(
                                     secured.ProbeCommand({mode, "--seconds", "8"}, ""), secured.log(mode))));
    std::vector<std::string> args = {mode, "--seconds", "8"};
    args.insert(args.end(), foreign_learner.begin(), foreign_learner.end());
    intruders.emplace_back(std::string("foreign-") + mode,
                           secured.children.Add(testing::Spawn(secured.ProbeCommand(args, ""),
                                                               secured.log(std::string("foreign-") + mode))));
  }
  ASSERT_EQ(secured.Probe({"listen", "--seconds", "20"}, "monitor", &out), 0) << out;
  EXPECT_NE(out.find("received 1"), std::string::npos) << "the monitor identity got no metrics: " << out;

  // 4. Identities beyond their permissions: refused by access control, where the same identity
  //    is allowed what its role may do.
  EXPECT_EQ(secured.Probe({"write", "--topic", "qs/weights"}, "actor-1", &out), 3) << out;
  EXPECT_NE(out.find("Not Allowed By Security"), std::string::npos) << out;
  EXPECT_EQ(secured.Probe({"write", "--topic", "qs/status"}, "actor-1", &out), 0) << out;
  for (const char* topic : {"qs/run", "qs/rollout", "qs/weights", "qs/metrics", "qs/episode", "qs/status"}) {
    EXPECT_EQ(secured.Probe({"write", "--topic", topic}, "monitor", &out), 3) << topic << ": " << out;
    EXPECT_NE(out.find("Not Allowed By Security"), std::string::npos) << topic << ": " << out;
  }
  for (const auto& [name, pid] : intruders) {
    ASSERT_NE(testing::WaitExit(pid, 30s), -1) << name << " did not end";
    const std::string result = testing::ReadText(secured.log(name));
    const bool flood = name.find("flood") != std::string::npos;
    EXPECT_NE(result.find(flood ? "matched_readers 0 written " : "matched_writers 0 received 0 "), std::string::npos)
        << name << " reached the run: " << result;
    // Without a keystore every topic opens; the stranger's learner opens what its role may.
    EXPECT_NE(result.find(name.rfind("foreign", 0) == 0 ? (flood ? "topics 4" : "topics 3") : "topics 6"),
              std::string::npos)
        << name << ": " << result;
  }

  // 5. The wire: no chunk or weights bytes in the clear, though they crossed it.
  const uint64_t updates_seen = progress.last_update();
  progress.Until(60s, [&] { return progress.last_update() >= updates_seen + 2; });
  EXPECT_EQ(capture->frames_containing(kChunkPattern), 0u) << "a chunk header crossed in the clear";
  EXPECT_EQ(capture->frames_containing(kWeightsPattern), 0u) << "weights crossed in the clear";
  EXPECT_GT(capture->frames_containing(kCertificatePattern), 0u) << "the capture saw no handshake";
  EXPECT_GT(capture->udp_bytes_from(lan->address(1)), 100000u) << "too little of actor 0's data crossed to tell";
  std::printf("[ secure ] %lu frames on the learner's wire; %lu UDP bytes from actor 0, %lu from host 2\n",
              static_cast<unsigned long>(capture->frames()),
              static_cast<unsigned long>(capture->udp_bytes_from(lan->address(1))),
              static_cast<unsigned long>(capture->udp_bytes_from(lan->address(2))));
  capture.reset();

  // 6. Actor 1's link cut for 10 s: the learner goes on with actor 0, and after the link is back
  //    (rediscovery, then a new handshake) it trains on actor 1's chunks of new weights again.
  ASSERT_TRUE(lan->SetLink(2, false));
  const uint64_t update_at_cut = progress.last_update();
  progress.Until(10s, [] { return false; });
  ASSERT_TRUE(lan->SetLink(2, true));
  const auto t_up = Clock::now();
  const uint64_t version_at_up = progress.version;
  const uint64_t updates_during_cut = progress.last_update() - update_at_cut;
  EXPECT_GE(updates_during_cut, 2u) << "training stopped while actor 1 was cut off";
  Clock::time_point t_rejoined;
  ASSERT_TRUE(progress.Until(60s, [&] {
    for (const auto& [b, t] : progress.batches) {
      const auto it = b.actors.find(1);
      if (t > t_up && it != b.actors.end() && it->second.max_version >= version_at_up) {
        t_rejoined = t;
        return true;
      }
    }
    return false;
  })) << "actor 1's chunks were not trained on again within 60 s of its link coming back; see " << dir;
  std::printf("[ secure ] %lu updates during the 10 s cut; actor 1 trained on again %.1f s after link-up\n",
              static_cast<unsigned long>(updates_during_cut),
              std::chrono::duration<double>(t_rejoined - t_up).count());

  // 7. SIGTERM: a checkpoint and exit 0; --resume goes on from it with the same identities.
  kill(secured.learner(), SIGTERM);
  const int status = testing::WaitExit(secured.learner(), 30s);
  ASSERT_NE(status, -1) << "the learner did not stop on SIGTERM; see " << dir;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "see " << dir;
  progress.Poll();
  const uint64_t last_before = progress.last_update();
  secured.StartLearner(true);
  EXPECT_TRUE(progress.Until(60s, [&] { return progress.last_update() > last_before; }))
      << "the resumed secured learner trained no update; see " << dir;

  // Nothing of the outsider's garbage was counted, by the first learner or the resumed one.
  const std::vector<std::string> lines = testing::ReadLines(secured.metrics());
  ASSERT_FALSE(lines.empty());
  for (const std::string& line : lines) {
    for (const char* key : {"unparsable", "wrong_run", "bad_shape", "non_finite", "bad_value", "episode_unparsable",
                            "status_unparsable", "status_wrong_run"}) {
      EXPECT_EQ(testing::JsonNumber(line, key).value_or(0), 0u) << key << " in " << line;
    }
  }
  kill(secured.learner(), SIGTERM);
  testing::WaitExit(secured.learner(), 30s);
}

}  // namespace
}  // namespace qs

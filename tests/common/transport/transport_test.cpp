// Transport tests over real sockets on loopback with the shipped "local" profile: in-process
// pairs of participants and, for what must cross a process boundary (exact bytes, late joiners,
// back-pressure, liveliness), the helper transport_peer. Each test process uses its own domain
// (from its pid) and each test its own run ids, so concurrent runs do not see each other.
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/error.h"
#include "common/transport/dds_check.h"
#include "common/transport/participant.h"
#include "common/transport/qos.h"
#include "common/transport/reader.h"
#include "common/transport/transport_config.h"
#include "common/transport/writer.h"
#include "tests/integration/process.h"

namespace qs {
namespace {

using namespace std::chrono_literals;
using google::protobuf::util::MessageDifferencer;
using Clock = std::chrono::steady_clock;
using testing::ChildProcess;

uint32_t TestDomain() { return 1 + static_cast<uint32_t>(getpid()) % 200; }

std::string RunId(const std::string& name) { return "t" + std::to_string(getpid()) + "-" + name; }

TransportConfig TestConfig() {
  TransportConfig cfg;
  cfg.set_domain_id(TestDomain());
  return cfg;
}

std::vector<std::string> PeerArgs(const std::string& mode, const std::string& run,
                                  const std::vector<std::string>& more = {}) {
  std::vector<std::string> argv = {QS_TRANSPORT_PEER, mode, std::to_string(TestDomain()), run};
  argv.insert(argv.end(), more.begin(), more.end());
  return argv;
}

// A full-size chunk (64 steps of 3 x 84 x 84 bytes: about 1.35 MB) with content from seed.
RolloutChunk MakeChunk(uint64_t index, uint32_t seed, int steps = 64) {
  std::mt19937 rng(seed);
  RolloutChunk c;
  c.set_run_id("run");
  c.set_actor_id(3);
  c.set_env_id(seed % 16);
  c.set_chunk_index(index);
  c.set_policy_version(7);
  c.set_num_steps(steps);
  c.set_lstm_hidden(256);
  std::string obs(size_t(steps) * 3 * 84 * 84, '\0');
  for (char& b : obs) b = static_cast<char>(rng());
  c.set_observations(obs);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int t = 0; t < steps; ++t) {
    for (int k = 0; k < 9; ++k) c.add_action_vectors(u(rng));
    c.add_episode_starts(t == 0);
    c.add_episode_ids(42);
    c.add_actions(static_cast<int>(rng() % 6));
    c.add_log_probs(u(rng));
    c.add_values(u(rng));
    c.add_rewards(u(rng));
    c.add_terminated(false);
    c.add_truncated(t == steps - 1);
    c.add_truncation_values(u(rng));
  }
  c.set_bootstrap_value(0.5f);
  for (int i = 0; i < 256; ++i) c.add_initial_h(u(rng)), c.add_initial_c(u(rng));
  return c;
}

PolicyWeights MakeWeights(uint64_t version, int n) {
  PolicyWeights w;
  w.set_version(version);
  w.set_layout_hash(0x1234abcd5678ef00ull);
  auto* t = w.add_layout();
  t->set_name("all");
  t->add_shape(n);
  t->set_offset(0);
  w.mutable_parameters()->Resize(n, 0.0f);
  for (int i = 0; i < n; ++i) w.set_parameters(i, static_cast<float>(version) + i * 1e-6f);
  return w;
}

// Takes until n messages have arrived or the timeout passes.
template <typename Msg>
std::vector<Received<Msg>> TakeN(Reader<Msg>& reader, size_t n, std::chrono::milliseconds timeout) {
  std::vector<Received<Msg>> got;
  const auto deadline = Clock::now() + timeout;
  // The loop's own conditions decide; a timeout or a shutdown only ends one wait.
  while (got.size() < n && Clock::now() < deadline) (void)reader.Take(&got, deadline - Clock::now(), n - got.size());
  return got;
}

// Round trip of one message type within one process (two participants, one domain).
template <typename Msg>
void ExpectRoundTrip(const Topic<Msg>& topic, const Msg& msg, const std::string& run) {
  SCOPED_TRACE(topic.name());
  const TransportConfig cfg = TestConfig();
  Participant a(cfg, "a"), b(cfg, "b");
  Reader<Msg> reader(b, topic, run, cfg);
  Writer<Msg> writer(a, topic, run, "src", cfg);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  // One at a time: on keep-last 1 topics (run, weights) a second write replaces an untaken first.
  std::vector<Received<Msg>> got;
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(writer.Write(msg));
    for (auto& r : TakeN(reader, 1, 5s)) got.push_back(std::move(r));
  }
  ASSERT_EQ(got.size(), 2u);
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_TRUE(MessageDifferencer::Equals(got[i].message, msg));
    EXPECT_EQ(got[i].source, "src");
    EXPECT_EQ(got[i].sequence, i + 1);
  }
  EXPECT_EQ(reader.counters().malformed(), 0u);
  EXPECT_EQ(reader.counters().lost, 0u);
  EXPECT_EQ(reader.counters().deserialised, 0u);  // read in place from Cyclone's serialised sample
}

TEST(TransportConfigTest, OutOfRangeFieldsAreNamed) {
  auto message = [](auto mutate) {
    TransportConfig cfg;
    mutate(cfg);
    try {
      ValidateTransport(cfg);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message([](TransportConfig&) {}), "accepted");
  EXPECT_NE(message([](TransportConfig& c) { c.set_domain_id(231); }).find("transport.domain_id = 231"),
            std::string::npos);
  EXPECT_NE(message([](TransportConfig& c) { c.set_rollout_queue_depth(0); }).find("transport.rollout_queue_depth"),
            std::string::npos);
  EXPECT_NE(message([](TransportConfig& c) { c.set_history_depth(0); }).find("transport.history_depth"),
            std::string::npos);
  EXPECT_NE(message([](TransportConfig& c) { c.set_max_policy_lag(-1); }).find("transport.max_policy_lag"),
            std::string::npos);
  EXPECT_NE(message([](TransportConfig& c) { c.set_liveliness_lease_s(0.5f); }).find("transport.liveliness_lease_s"),
            std::string::npos);
  EXPECT_NE(message([](TransportConfig& c) { c.set_peers("a,b c"); }).find("transport.peers"), std::string::npos);
}

TEST(TransportConfigTest, RunIdMustBeAPlainPartitionName) {
  EXPECT_NO_THROW(ValidateRunId("multi-room_2.v1"));
  EXPECT_THROW(ValidateRunId(""), ConfigError);
  EXPECT_THROW(ValidateRunId("run*"), ConfigError);  // a partition wildcard would match other runs
  EXPECT_THROW(ValidateRunId("a?"), ConfigError);
  EXPECT_THROW(ValidateRunId(std::string(65, 'a')), ConfigError);
  try {
    ValidateRunId("x y", "--run");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--run"), std::string::npos);
  }
}

TEST(TransportConfigTest, ProfilesResolveToCycloneConfigurations) {
  TransportConfig cfg;
  EXPECT_EQ(cfg.profile(), "local");
  EXPECT_NE(CycloneConfig(cfg).find("<MaxMessageSize>65500B</MaxMessageSize>"), std::string::npos);
  cfg.set_profile("multihost");
  EXPECT_NE(CycloneConfig(cfg).find("QS_DDS_INTERFACE"), std::string::npos);
  cfg.set_profile("common/transport/profiles/cyclonedds-local.xml");  // tests run in the source tree
  EXPECT_EQ(CycloneConfig(cfg).rfind("file:///", 0), 0u);
  cfg.set_profile("/nonexistent/cyclone.xml");
  EXPECT_THROW(CycloneConfig(cfg), ConfigError);
  cfg.set_profile("<CycloneDDS/>");
  cfg.set_peers("10.0.0.1, host-2:7410");
  const std::string s = CycloneConfig(cfg);
  EXPECT_EQ(s.rfind("<CycloneDDS/>,", 0), 0u);
  EXPECT_NE(s.find("<Peer Address=\"10.0.0.1\"/><Peer Address=\"host-2:7410\"/>"), std::string::npos);
}

TEST(ParticipantTest, InvalidConfigurationIsATransportErrorNamingTheCall) {
  TransportConfig cfg = TestConfig();
  cfg.set_domain_id(TestDomain() + 1);  // not open in this process yet
  cfg.set_profile("<CycloneDDS><Domain Id=\"any\"><General><NoSuchSetting>1</NoSuchSetting></General></Domain></CycloneDDS>");
  try {
    Participant p(cfg);
    FAIL() << "a configuration Cyclone rejects was accepted";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("dds_create_domain"), std::string::npos) << e.what();
  }
}

TEST(ParticipantTest, OneDomainOneConfigurationPerProcess) {
  const TransportConfig cfg = TestConfig();
  Participant a(cfg);
  TransportConfig other = cfg;
  other.set_profile("multihost");
  EXPECT_THROW(Participant b(other), ConfigError);
  Participant c(cfg);  // the same configuration shares the domain
  EXPECT_EQ(c.domain_id(), a.domain_id());
}

TEST(TransportTest, EveryMessageTypeRoundTrips) {
  RunConfig run;
  run.set_run_id("round-trip");
  run.mutable_ppo()->set_n_envs(4);
  run.mutable_transport()->set_domain_id(12);
  ExpectRoundTrip(kRunTopic, run, RunId("rt-run"));

  ExpectRoundTrip(kRolloutTopic, MakeChunk(5, 1), RunId("rt-rollout"));
  ExpectRoundTrip(kWeightsTopic, MakeWeights(9, 100000), RunId("rt-weights"));

  TrainingMetrics m;
  m.set_run_id("round-trip");
  m.set_update(3);
  m.set_policy_loss(-0.25f);
  m.set_approx_kl(0.01f);
  m.mutable_dropped()->set_stale(2);
  m.mutable_episodes()->set_success_rate(0.5f);
  m.set_actors_alive(2);
  ExpectRoundTrip(kMetricsTopic, m, RunId("rt-metrics"));

  EpisodeSummary e;
  e.set_run_id("round-trip");
  e.set_seed(1000001);
  e.set_steps(512);
  e.set_episode_return(3.5f);
  e.set_success(true);
  e.set_success_step(300);
  e.set_final_entropy(0.04f);
  for (int i = 0; i < 513; ++i) {
    PoseSample* p = e.add_poses();
    p->set_x(i * 0.1f);
    p->set_yaw(i * 0.01f);
  }
  ExpectRoundTrip(kEpisodeTopic, e, RunId("rt-episode"));

  Heartbeat actor;
  actor.set_run_id("round-trip");
  actor.mutable_actor()->set_actor_id(2);
  actor.mutable_actor()->set_host("box");
  actor.mutable_actor()->set_state(STATE_RUNNING);
  ExpectRoundTrip(kStatusTopic, actor, RunId("rt-status-actor"));
  Heartbeat learner;
  learner.set_run_id("round-trip");
  learner.mutable_learner()->set_update(4);
  learner.mutable_learner()->set_state(STATE_CHECKPOINTING);
  ExpectRoundTrip(kStatusTopic, learner, RunId("rt-status-learner"));
}

TEST(TransportTest, CrossProcessRoundTripIsExact) {
  const TransportConfig cfg = TestConfig();
  const std::string run = RunId("echo");
  constexpr int kChunks = 12;
  Participant p(cfg);
  Writer<RolloutChunk> writer(p, kRolloutTopic, run, "actor-3", cfg);
  Reader<RolloutChunk> echoes(p, kRolloutTopic, run + "-echo", cfg);
  ChildProcess peer(PeerArgs("echo", run, {std::to_string(kChunks)}));
  ASSERT_EQ(peer.ReadLine(10s), "ready");
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  std::vector<RolloutChunk> sent;
  for (int i = 0; i < kChunks; ++i) {
    sent.push_back(MakeChunk(i, 100 + i, i % 2 ? 64 : 8));
    while (!writer.Write(sent.back())) {
    }
  }
  // One at a time through recycled messages: a reused message must not keep anything of the
  // previous one (chunks differ in content and in size).
  std::vector<Received<RolloutChunk>> got;
  int seen = 0;
  const auto deadline = Clock::now() + 15s;
  while (seen < kChunks && Clock::now() < deadline) {
    echoes.Recycle(&got);
    if (echoes.Take(&got, 1s, 1) != WaitResult::kData) continue;
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].message.SerializeAsString(), sent[seen].SerializeAsString()) << "chunk " << seen;
    EXPECT_EQ(got[0].source, "echo");
    EXPECT_EQ(got[0].sequence, uint64_t(seen + 1));
    ++seen;
  }
  ASSERT_EQ(seen, kChunks);
  EXPECT_EQ(peer.ReadLine(10s), "echoed " + std::to_string(kChunks) + " acked 1");
  EXPECT_EQ(peer.Wait(5s), 0);
}

TEST(TransportTest, PartitionsIsolateRuns) {
  const TransportConfig cfg = TestConfig();
  const std::string run_a = RunId("iso-a"), run_b = RunId("iso-b");
  Participant p(cfg), q(cfg);
  Reader<TrainingMetrics> reader_a(q, kMetricsTopic, run_a, cfg), reader_b(q, kMetricsTopic, run_b, cfg);
  Writer<TrainingMetrics> writer_a(p, kMetricsTopic, run_a, "learner", cfg);
  Writer<TrainingMetrics> writer_b(p, kMetricsTopic, run_b, "learner", cfg);
  ASSERT_TRUE(writer_a.WaitForReaders(1, 5s));
  ASSERT_TRUE(writer_b.WaitForReaders(1, 5s));
  for (int i = 0; i < 5; ++i) {
    TrainingMetrics m;
    m.set_update(i);
    m.set_run_id(run_a);
    ASSERT_TRUE(writer_a.Write(m));
    m.set_run_id(run_b);
    ASSERT_TRUE(writer_b.Write(m));
  }
  auto got_a = TakeN(reader_a, 5, 5s);
  auto got_b = TakeN(reader_b, 5, 5s);
  // No window to wait for crossings: each writer is matched to its own run's reader only
  // (asserted below), so the other run's reader is never sent anything.
  reader_a.TakeAvailable(&got_a);
  reader_b.TakeAvailable(&got_b);
  ASSERT_EQ(got_a.size(), 5u);
  ASSERT_EQ(got_b.size(), 5u);
  for (const auto& r : got_a) EXPECT_EQ(r.message.run_id(), run_a);
  for (const auto& r : got_b) EXPECT_EQ(r.message.run_id(), run_b);
  EXPECT_EQ(writer_a.matched_readers(), 1);  // partitions are not even matched
  EXPECT_EQ(reader_b.matched_writers(), 1);
}

TEST(TransportTest, LateJoinerGetsTheLatestWeightsAtOnce) {
  const TransportConfig cfg = TestConfig();
  const std::string run = RunId("late");
  constexpr int kParams = 3600000;  // the thesis network's size: about 14 MB
  Participant p(cfg);
  Writer<PolicyWeights> writer(p, kWeightsTopic, run, "learner", cfg);
  for (uint64_t v = 1; v <= 3; ++v) ASSERT_TRUE(writer.Write(MakeWeights(v, kParams)));
  ASSERT_EQ(writer.matched_readers(), 0);  // nobody was listening

  ChildProcess peer(PeerArgs("late-weights", run));
  ASSERT_EQ(peer.ReadLine(10s), "ready");
  const std::string line = peer.ReadLine(15s);
  std::istringstream in(line);
  std::string word;
  uint64_t version = 0, ms = 0, received = 0, params = 0;
  in >> word >> version >> word >> ms >> word >> received >> word >> params;
  EXPECT_EQ(version, 3u) << line;  // keep-last 1: only the newest survives
  EXPECT_EQ(received, 1u) << line;
  EXPECT_EQ(params, uint64_t(kParams)) << line;
  EXPECT_LT(ms, 5000u) << line;    // discovery plus 14 MB, not a heartbeat period or a republish
  EXPECT_EQ(peer.Wait(5s), 0);

  // In process as well, and a newer version after joining replaces the older one.
  Participant q(cfg);
  Reader<PolicyWeights> reader(q, kWeightsTopic, run, cfg);
  auto got = TakeN(reader, 1, 5s);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].message.version(), 3u);
  EXPECT_EQ(got[0].sequence, 3u);
  for (uint64_t v = 4; v <= 6; ++v) ASSERT_TRUE(writer.Write(MakeWeights(v, 1000)));
  ASSERT_TRUE(writer.WaitForAcks(5s));
  got.clear();
  reader.TakeAvailable(&got);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].message.version(), 6u);
  EXPECT_EQ(reader.counters().lost, 2u);  // 4 and 5 were superseded before they were taken
}

TEST(TransportTest, KeepAllRolloutAppliesBackPressureAndLosesNothing) {
  TransportConfig cfg = TestConfig();
  constexpr int kDepth = 4, kChunks = 48, kDelayMs = 25;
  cfg.set_rollout_queue_depth(kDepth);
  cfg.set_write_timeout_ms(50);
  const std::string run = RunId("backpressure");
  Participant p(cfg);
  Writer<RolloutChunk> writer(p, kRolloutTopic, run, "actor-1", cfg);
  ChildProcess peer(PeerArgs("slow-reader", run, {std::to_string(kChunks), std::to_string(kDelayMs), std::to_string(kDepth)}));
  ASSERT_EQ(peer.ReadLine(10s), "ready");
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  const RolloutChunk base = MakeChunk(0, 7);  // full size, 1.35 MB: 65 MB in all
  int timeouts = 0;
  const auto t0 = Clock::now();
  for (int i = 0; i < kChunks; ++i) {
    RolloutChunk c = base;
    c.set_chunk_index(i);
    while (!writer.Write(c)) ++timeouts;  // back-pressure: nothing is dropped, the writer waits
  }
  const double write_s = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_EQ(peer.ReadLine(20s), "received 48 lost 0 ordered 1");
  EXPECT_EQ(peer.Wait(5s), 0);
  // The reader takes one chunk per kDelayMs. The writer can run ahead by at most what it may
  // have unacknowledged (WhcHigh, 32 MB in the local profile) plus the reader's kDepth; the rest
  // of the writes must wait for the reader. Without back-pressure they take a few ms.
  const double ahead = 32e6 / double(base.ByteSizeLong()) + kDepth;
  const double must_wait_s = (kChunks - ahead - 1) * kDelayMs / 1000.0;
  EXPECT_GT(write_s, 0.8 * must_wait_s) << "writes took " << write_s << " s";
  std::printf("back-pressure: %d chunks written in %.3f s (reader needs %.3f s), %d write timeouts\n", kChunks,
              write_s, kChunks * kDelayMs / 1000.0, timeouts);
}

TEST(TransportTest, MalformedPayloadsAreCountedNotThrown) {
  const TransportConfig cfg = TestConfig();
  const std::string run = RunId("malformed");
  Participant p(cfg), q(cfg);
  Reader<RolloutChunk> reader(q, kRolloutTopic, run, cfg);
  EnvelopeWriter raw(p, Channel::kRollout, run, "mallory", cfg);
  ASSERT_TRUE(raw.WaitForReaders(1, 5s));
  const std::string good = MakeChunk(1, 3, 2).SerializeAsString();
  const std::vector<uint8_t> garbage = {0xff, 0xff, 0xff, 0xff, 0x07};  // wire type 7 does not exist
  const std::string truncated = good.substr(0, good.size() / 2);
  ASSERT_TRUE(raw.Write(nullptr, 0));
  ASSERT_TRUE(raw.Write(garbage.data(), garbage.size()));
  ASSERT_TRUE(raw.Write(reinterpret_cast<const uint8_t*>(truncated.data()), truncated.size()));
  ASSERT_TRUE(raw.Write(reinterpret_cast<const uint8_t*>(good.data()), good.size()));
  std::vector<Received<RolloutChunk>> got;
  ASSERT_NO_THROW(got = TakeN(reader, 1, 5s));
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].message.SerializeAsString(), good);
  EXPECT_EQ(got[0].sequence, 4u);
  const ReaderCounters c = reader.counters();
  EXPECT_EQ(c.received, 4u);
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.empty, 1u);
  EXPECT_EQ(c.unparsable, 2u);
  EXPECT_EQ(c.malformed(), 3u);
  EXPECT_EQ(c.lost, 0u);
  EXPECT_EQ(c.deserialised, 0u);

  Writer<RolloutChunk> typed(p, kRolloutTopic, run, "w", cfg);
  EXPECT_THROW((void)typed.Write(RolloutChunk()), std::invalid_argument);  // would be read as malformed
}

TEST(TransportTest, ShutdownWakesAWaitingReaderPromptly) {
  const TransportConfig cfg = TestConfig();
  Participant p(cfg);
  Reader<RolloutChunk> chunks(p, kRolloutTopic, RunId("shutdown"), cfg);
  Reader<Heartbeat> status(p, kStatusTopic, RunId("shutdown"), cfg);
  Writer<RolloutChunk> writer(p, kRolloutTopic, RunId("shutdown"), "w", cfg);
  WaitResult reader_result = WaitResult::kData, group_result = WaitResult::kData;
  bool matched = true;
  Clock::time_point woke_reader, woke_group, woke_match;
  std::thread t1([&] {
    std::vector<Received<RolloutChunk>> got;
    reader_result = chunks.Take(&got, 30s);
    woke_reader = Clock::now();
  });
  std::thread t2([&] {
    WaitGroup group(p);
    group.Add(status.endpoint());
    group_result = group.Wait(30s);
    woke_group = Clock::now();
  });
  std::thread t3([&] {
    matched = writer.WaitForReaders(5, 30s);
    woke_match = Clock::now();
  });
  std::this_thread::sleep_for(300ms);
  const auto requested = Clock::now();
  p.RequestShutdown();
  t1.join();
  t2.join();
  t3.join();
  EXPECT_EQ(reader_result, WaitResult::kShutdown);
  EXPECT_EQ(group_result, WaitResult::kShutdown);
  EXPECT_FALSE(matched);
  for (auto woke : {woke_reader, woke_group, woke_match}) EXPECT_LT(woke - requested, 500ms);
  // Sticky: a later wait returns at once.
  std::vector<Received<RolloutChunk>> got;
  const auto t = Clock::now();
  EXPECT_EQ(chunks.Take(&got, 10s), WaitResult::kShutdown);
  EXPECT_LT(Clock::now() - t, 100ms);
}

TEST(TransportTest, WaitGroupWakesOnAnyReader) {
  const TransportConfig cfg = TestConfig();
  const std::string run = RunId("group");
  Participant p(cfg);
  Reader<RolloutChunk> chunks(p, kRolloutTopic, run, cfg);
  Reader<Heartbeat> status(p, kStatusTopic, run, cfg);
  Writer<Heartbeat> writer(p, kStatusTopic, run, "actor-1", cfg);
  WaitGroup group(p);
  group.Add(chunks.endpoint());
  group.Add(status.endpoint());
  EXPECT_EQ(group.Wait(50ms), WaitResult::kTimeout);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  Heartbeat hb;
  hb.set_run_id(run);
  ASSERT_TRUE(writer.Write(hb));
  EXPECT_EQ(group.Wait(5s), WaitResult::kData);
  std::vector<Received<Heartbeat>> got;
  EXPECT_EQ(status.TakeAvailable(&got), 1u);
}

TEST(TransportTest, LivelinessNoticesAProcessThatDies) {
  TransportConfig cfg = TestConfig();
  cfg.set_liveliness_lease_s(1.0f);
  cfg.set_heartbeat_period_s(0.1f);
  const std::string run = RunId("liveliness");
  Participant p(cfg);
  Reader<Heartbeat> status(p, kStatusTopic, run, cfg);
  ChildProcess peer(PeerArgs("heartbeat", run, {"1.0"}));
  ASSERT_EQ(peer.ReadLine(10s), "ready");
  auto got = TakeN(status, 1, 5s);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].message.actor().pid(), peer.pid());
  EXPECT_EQ(status.alive_writers(), 1);
  peer.Kill();  // SIGKILL: no goodbye on the wire
  const auto killed = Clock::now();
  while (status.alive_writers() > 0 && Clock::now() - killed < 5s) std::this_thread::sleep_for(50ms);
  EXPECT_EQ(status.alive_writers(), 0);
  EXPECT_LT(Clock::now() - killed, 3s);  // the 1 s lease, not the 10 s participant lease
}

}  // namespace
}  // namespace qs

// Garbage on every topic a learner and an actor read, published as raw envelopes from this test
// process beside a real training run (docs/reliability.md, "Hostile input"): random bytes,
// empty and truncated payloads, length prefixes that claim gigabytes, well-formed messages with
// wrong shapes, NaN and infinity, a wrong layout hash, another run's id. Both processes must
// survive, keep training, stay within a memory bound, and count every message they refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

#include "common/config/text_config.h"
#include "common/nn/network_config.h"
#include "common/nn/policy_net.h"
#include "common/nn/weights_io.h"
#include "common/rollout/rollout_chunk.h"
#include "common/transport/writer.h"
#include "learner/service/metrics_log.h"
#include "learner/service/side_input.h"
#include "proto/episode.pb.h"
#include "tests/integration/process.h"
#include "tests/integration/run_helpers.h"
#include "tests/rollout_payloads.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Bytes = std::string;

Bytes Random(std::mt19937_64& rng, size_t n) {
  Bytes b(n, '\0');
  for (char& c : b) c = static_cast<char>(rng());
  return b;
}
Bytes Varint(uint64_t v) {
  Bytes b;
  for (; v >= 0x80; v >>= 7) b.push_back(static_cast<char>(v | 0x80));
  b.push_back(static_cast<char>(v));
  return b;
}
// A length-delimited field whose length claims `claimed` bytes, followed by only a few.
Bytes HugeField(int field, uint64_t claimed) { return Varint(uint64_t(field) << 3 | 2) + Varint(claimed) + "abcd"; }
Bytes Serialize(const google::protobuf::Message& m) { return m.SerializeAsString(); }
Bytes Truncated(const google::protobuf::Message& m) {
  const Bytes b = m.SerializeAsString();
  return b.substr(0, b.size() / 2 + 1);
}

// The kinds of garbage every topic gets, in the message type of that topic where it matters.
template <typename Msg>
std::vector<Bytes> CommonGarbage(std::mt19937_64& rng, const Msg& valid, const std::vector<int>& bytes_fields) {
  std::vector<Bytes> out;
  for (size_t n : {1, 7, 64, 1000, 65536}) out.push_back(Random(rng, n));
  out.push_back(Random(rng, 4 << 20));  // 4 MB of noise
  out.push_back("");                    // empty payload
  out.push_back(Truncated(valid));
  for (int f : bytes_fields) {
    out.push_back(HugeField(f, 1ull << 31));   // a string / bytes / packed field claiming 2 GB
    out.push_back(HugeField(f, ~0ull >> 1));   // ... 2^63
  }
  return out;
}

// Publishes each payload as one envelope and waits until the readers acknowledged all.
void Publish(EnvelopeWriter& w, const std::vector<Bytes>& payloads) {
  for (const Bytes& p : payloads) {
    while (!w.Write(reinterpret_cast<const uint8_t*>(p.data()), p.size())) {
    }
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_TRUE(w.WaitForAcks(10s));
}

TEST(HostileInputTest, GarbageOnEveryTopicIsCountedAndTrainingGoesOn) {
  const uint32_t domain = testing::DomainAt(22);
  const std::string run = "hostile";
  const io::TempDir tmp;
  const fs::path dir(tmp.path());
  testing::KillChildrenOnExit children;  // a failed ASSERT leaves no process behind
  std::ofstream(dir / "tiny.pbtxt") << testing::TinyRunConfig(run, domain, 64 * 100000);
  RunConfig cfg;
  LoadConfigFile((dir / "tiny.pbtxt").string(), &cfg);
  const nn::PolicyNetConfig net_cfg = nn::FromProto(cfg.network());
  std::mt19937_64 rng(6);

  TransportConfig tc;
  tc.set_domain_id(domain);
  Participant participant(tc, "test");
  testing::RunListener listener(participant, run, tc);
  pid_t learner = 0, actor = 0;
  auto logs = [&] {
    return "learner " + testing::State(learner) + ", actor " + testing::State(actor) + "\n" +
           testing::ReadText(dir / "learner.log") + testing::ReadText(dir / "actor0.log");
  };

  // Before the actor starts: run configs it must skip when it joins (transient-local, so they
  // are delivered to it at once): another run's, and one whose network would need 10^11 floats.
  EnvelopeWriter early_run(participant, Channel::kRun, run, "learner-impostor", tc);
  RunConfig other_run = cfg;
  other_run.set_run_id("another-run");
  RunConfig huge_net = cfg;
  huge_net.mutable_network()->set_image_size(1024);
  huge_net.mutable_network()->set_conv3_channels(1024);
  huge_net.mutable_network()->set_encoder_features(8192);
  const Bytes early = Serialize(huge_net);
  ASSERT_TRUE(early_run.Write(reinterpret_cast<const uint8_t*>(early.data()), early.size()));

  learner = children.Add(testing::Spawn({QS_LEARNER_BIN, "--config", (dir / "tiny.pbtxt").string(), "--runs-dir",
                                        (dir / "runs").string()},
                                       (dir / "learner.log").string()));
  actor = children.Add(testing::Spawn({QS_ACTOR_BIN, "--run", run, "--actor-id", "0", "--envs", "1",
                                      "--domain=" + std::to_string(domain)},
                                     (dir / "actor0.log").string()));
  ASSERT_TRUE(listener.WaitForUpdate(2, 90s)) << logs();
  // The actor joined the learner's run, not the impostor's, and counted the impostor's config.
  ASSERT_TRUE(listener.WaitFor([](const auto&, const auto& a) { return a.count(0) && a.at(0).run_config_rejected() >= 1; }, 10s));
  const int64_t learner_rss0 = testing::StatusKb(learner, "VmRSS"), actor_rss0 = testing::StatusKb(actor, "VmRSS");

  // ---- The learner's topics. Expected counts come from the same parse the readers do; which
  // check refuses a message that parses is fixed by how it was made.
  RolloutChunk good_chunk;
  {
    RolloutBatch b;
    b.Allocate(1, cfg.ppo().seq_len(), cfg.ppo().seq_len(), net_cfg.image_size, net_cfg.action_vector_size,
               net_cfg.lstm_hidden);
    ChunkFromBatchRow(b, 0, ObsEncoding{}, &good_chunk);
    good_chunk.set_run_id(run);
    good_chunk.set_actor_id(777);
  }
  DroppedChunks want_chunks;
  std::vector<Bytes> chunks = CommonGarbage(rng, good_chunk, {1, 11, 12, 23});
  const ChunkShape shape{run, cfg.ppo().seq_len(), net_cfg.image_size, net_cfg.action_vector_size, net_cfg.lstm_hidden,
                         net_cfg.n_actions};
  auto chunk_variant = [&](auto edit) {
    RolloutChunk c = good_chunk;
    edit(&c);
    chunks.push_back(Serialize(c));
  };
  chunk_variant([&](RolloutChunk* c) { c->set_run_id("another-run"); });
  chunk_variant([](RolloutChunk* c) { c->set_lstm_hidden(1 << 30); });                 // shape claims 2^30
  chunk_variant([](RolloutChunk* c) { c->set_num_steps(std::numeric_limits<int32_t>::max()); });
  chunk_variant([](RolloutChunk* c) { c->mutable_observations()->resize(10); });
  chunk_variant([](RolloutChunk* c) { c->mutable_rewards()->RemoveLast(); });
  chunk_variant([](RolloutChunk* c) { c->set_rewards(3, std::numeric_limits<float>::quiet_NaN()); });
  chunk_variant([](RolloutChunk* c) { c->set_initial_h(0, std::numeric_limits<float>::infinity()); });
  chunk_variant([](RolloutChunk* c) { c->set_bootstrap_value(-std::numeric_limits<float>::infinity()); });
  chunk_variant([](RolloutChunk* c) { c->set_actions(0, 99); });
  chunk_variant([](RolloutChunk* c) { c->set_log_probs(1, 5.0f); });
  // Compressed observations (transport.obs_codec zstd) that lie: garbage, a frame of fewer bytes
  // than the shape, and a header claiming 4 GB.
  const size_t obs_bytes = static_cast<size_t>(cfg.ppo().seq_len()) * 3 * net_cfg.image_size * net_cfg.image_size;
  chunk_variant([](RolloutChunk* c) { c->set_obs_codec(OBS_ZSTD), c->set_observations("\x28\xb5\x2f\xfd garbage"); });
  chunk_variant([&](RolloutChunk* c) {
    const std::vector<uint8_t> fewer(obs_bytes / 2, 0);
    c->set_obs_codec(OBS_ZSTD);
    EncodeObservations(fewer.data(), fewer.size(), ObsEncoding{OBS_ZSTD, 1}, c->mutable_observations());
  });
  chunk_variant([](RolloutChunk* c) {
    c->set_obs_codec(OBS_ZSTD);
    c->set_observations(testing::ZstdFrameClaiming(1 << 17, uint64_t{1} << 32));
  });
  RolloutBatch scratch;  // where the learner would decode a chunk that passes the checks
  scratch.Allocate(1, cfg.ppo().seq_len(), cfg.ppo().seq_len(), net_cfg.image_size, net_cfg.action_vector_size,
                   net_cfg.lstm_hidden);
  for (const Bytes& p : chunks) {
    RolloutChunk c;
    if (p.empty() || !c.ParseFromString(p)) {
      want_chunks.set_unparsable(want_chunks.unparsable() + 1);
      continue;
    }
    ChunkProblem problem = CheckChunk(c, shape, nullptr);
    if (problem == ChunkProblem::kNone) problem = CopyChunkToBatchRow(c, 0, &scratch);
    switch (problem) {
      case ChunkProblem::kWrongRun: want_chunks.set_wrong_run(want_chunks.wrong_run() + 1); break;
      case ChunkProblem::kBadShape: want_chunks.set_bad_shape(want_chunks.bad_shape() + 1); break;
      case ChunkProblem::kNonFinite: want_chunks.set_non_finite(want_chunks.non_finite() + 1); break;
      case ChunkProblem::kBadValue: want_chunks.set_bad_value(want_chunks.bad_value() + 1); break;
      case ChunkProblem::kCorruptPayload: want_chunks.set_corrupt_payload(want_chunks.corrupt_payload() + 1); break;
      case ChunkProblem::kPayloadSize: want_chunks.set_payload_size(want_chunks.payload_size() + 1); break;
      case ChunkProblem::kPayloadClaim: want_chunks.set_payload_claim(want_chunks.payload_claim() + 1); break;
      case ChunkProblem::kNone: FAIL() << "a hostile chunk would be trained on";
    }
  }
  // Each crafted kind lands where it was aimed (3 NaN/Inf, 4 shapes, 2 values, 1 run, 3 payloads).
  EXPECT_GE(want_chunks.non_finite(), 3u);
  EXPECT_GE(want_chunks.bad_shape(), 4u);
  EXPECT_GE(want_chunks.bad_value(), 2u);
  EXPECT_GE(want_chunks.wrong_run(), 1u);
  EXPECT_GE(want_chunks.unparsable(), 8u);
  EXPECT_GE(want_chunks.corrupt_payload(), 1u);
  EXPECT_GE(want_chunks.payload_size(), 1u);
  EXPECT_GE(want_chunks.payload_claim(), 1u);

  EpisodeSummary good_episode;
  good_episode.set_run_id(run);
  good_episode.set_steps(10);
  good_episode.set_success_step(-1);
  good_episode.add_poses()->set_x(1);
  std::vector<Bytes> episodes = CommonGarbage(rng, good_episode, {1, 13});
  for (auto edit : std::vector<std::function<void(EpisodeSummary*)>>{
           [](EpisodeSummary* e) { e->set_run_id("another-run"); },
           [](EpisodeSummary* e) { e->set_episode_return(std::numeric_limits<float>::quiet_NaN()); },
           [](EpisodeSummary* e) { e->set_final_entropy(std::numeric_limits<float>::infinity()); },
           [](EpisodeSummary* e) { e->set_steps(-5); }}) {
    EpisodeSummary e = good_episode;
    edit(&e);
    episodes.push_back(Serialize(e));
  }
  Heartbeat other_beat;  // another run's actor: must not count as alive here
  other_beat.set_run_id("another-run");
  other_beat.mutable_actor()->set_actor_id(555);
  std::vector<Bytes> beats = CommonGarbage(rng, other_beat, {1, 2});
  beats.push_back(Serialize(other_beat));
  SideInputFilter expect_side(run);
  RejectedInput want_side;
  uint64_t episode_unparsable = 0, status_unparsable = 0;
  for (const Bytes& p : episodes) {
    EpisodeSummary e;
    if (p.empty() || !e.ParseFromString(p)) ++episode_unparsable;
    else EXPECT_FALSE(expect_side.Episode(e)) << "a hostile episode summary would be used";
  }
  for (const Bytes& p : beats) {
    Heartbeat h;
    if (p.empty() || !h.ParseFromString(p)) ++status_unparsable;
    else EXPECT_FALSE(expect_side.Status(h)) << "a hostile heartbeat would be used";
  }
  ReaderCounters ep_counters, st_counters;
  ep_counters.unparsable = episode_unparsable;
  st_counters.unparsable = status_unparsable;
  expect_side.Fill(ep_counters, st_counters, &want_side);
  EXPECT_GE(want_side.episode_bad_value(), 3u);

  {  // Each topic from a source of its own: keep-last histories (64) are per source, and each
     // list is shorter, so none is superseded before the learner takes it.
    EnvelopeWriter w_chunks(participant, Channel::kRollout, run, "hostile-chunks", tc);
    EnvelopeWriter w_episodes(participant, Channel::kEpisode, run, "hostile-episodes", tc);
    EnvelopeWriter w_status(participant, Channel::kStatus, run, "hostile-status", tc);
    ASSERT_TRUE(w_chunks.WaitForReaders(1, 10s) && w_episodes.WaitForReaders(1, 10s) && w_status.WaitForReaders(1, 10s));
    ASSERT_LT(episodes.size(), 64u);
    ASSERT_LT(beats.size(), 64u);
    Publish(w_chunks, chunks);
    Publish(w_episodes, episodes);
    Publish(w_status, beats);
  }

  // ---- The actor's topics, one message at a time: qs/run and qs/weights keep one sample per
  // source, so the test waits until the actor's heartbeat has counted each before the next.
  nn::PolicyNet net(net_cfg);
  const PolicyWeights good_weights = nn::ToWeightsProto(net, 1000000);
  std::vector<std::pair<std::string, Bytes>> weights;  // source, payload
  for (const Bytes& p : CommonGarbage(rng, good_weights, {3, 4})) weights.emplace_back("hostile-weights", p);
  auto weights_variant = [&](const std::string& source, auto edit) {
    PolicyWeights w = good_weights;
    edit(&w);
    weights.emplace_back(source, Serialize(w));
  };
  weights_variant("hostile-weights", [](PolicyWeights* w) { w->set_layout_hash(w->layout_hash() + 1); });
  weights_variant("hostile-weights", [](PolicyWeights* w) { w->mutable_parameters()->RemoveLast(); });
  weights_variant("hostile-weights", [](PolicyWeights* w) { w->set_parameters(5, std::numeric_limits<float>::quiet_NaN()); });
  weights_variant("hostile-weights", [](PolicyWeights* w) { w->mutable_layout(0)->set_offset(3); });
  weights_variant("hostile-weights", [](PolicyWeights*) {});  // fits perfectly, but not the learner's
  std::vector<std::pair<std::string, Bytes>> run_configs;
  for (const Bytes& p : CommonGarbage(rng, cfg, {1})) run_configs.emplace_back("hostile-run", p);
  run_configs.emplace_back("hostile-run", Serialize(cfg));  // the right config, but not the learner's
  run_configs.emplace_back("learner", Serialize(other_run));  // posing as the learner: another run
  run_configs.emplace_back("learner", Serialize(huge_net));   // ... a network of 10^11 parameters
  RunConfig changed = cfg;
  changed.mutable_ppo()->set_seq_len(8);
  run_configs.emplace_back("learner", Serialize(changed));    // ... a run that changed under it
  RunConfig bad_env = cfg;
  bad_env.mutable_env()->set_max_steps(-1);
  run_configs.emplace_back("learner", Serialize(bad_env));

  const uint64_t before_actor_garbage = listener.last_update();
  auto feed_actor = [&](Channel channel, const std::vector<std::pair<std::string, Bytes>>& payloads, auto counted) {
    uint64_t want = counted(listener.actor(0));
    for (const auto& [source, p] : payloads) {
      EnvelopeWriter w(participant, channel, run, source, tc);
      ASSERT_TRUE(w.WaitForReaders(1, 10s));
      ASSERT_TRUE(w.Write(reinterpret_cast<const uint8_t*>(p.data()), p.size()));
      ASSERT_TRUE(w.WaitForAcks(10s));
      ++want;
      ASSERT_TRUE(listener.WaitFor([&](const auto&, const auto& a) { return counted(a.at(0)) >= want; }, 20s))
          << "payload of " << p.size() << " bytes from " << source << " was not counted: " << logs();
    }
  };
  feed_actor(Channel::kWeights, weights,
             [](const ActorStatus& s) { return s.weights_unparsable() + s.weights_rejected(); });
  feed_actor(Channel::kRun, run_configs,
             [](const ActorStatus& s) { return s.run_config_unparsable() + s.run_config_rejected(); });

  // ---- Training went on: two more updates after the garbage, so every message was taken.
  const uint64_t after = listener.last_update();
  ASSERT_TRUE(listener.WaitForUpdate(after + 2, 90s)) << logs();
  ASSERT_TRUE(testing::Running(learner)) << logs();
  ASSERT_TRUE(testing::Running(actor)) << logs();
  const TrainingMetrics m = listener.metrics().back();
  EXPECT_EQ(m.dropped().unparsable(), want_chunks.unparsable());
  EXPECT_EQ(m.dropped().wrong_run(), want_chunks.wrong_run());
  EXPECT_EQ(m.dropped().bad_shape(), want_chunks.bad_shape());
  EXPECT_EQ(m.dropped().non_finite(), want_chunks.non_finite());
  EXPECT_EQ(m.dropped().bad_value(), want_chunks.bad_value());
  EXPECT_EQ(m.dropped().corrupt_payload(), want_chunks.corrupt_payload());
  EXPECT_EQ(m.dropped().payload_size(), want_chunks.payload_size());
  EXPECT_EQ(m.dropped().payload_claim(), want_chunks.payload_claim());
  EXPECT_EQ(m.rejected().episode_unparsable(), want_side.episode_unparsable());
  EXPECT_EQ(m.rejected().episode_wrong_run(), want_side.episode_wrong_run());
  EXPECT_EQ(m.rejected().episode_bad_value(), want_side.episode_bad_value());
  EXPECT_EQ(m.rejected().status_unparsable(), want_side.status_unparsable());
  EXPECT_EQ(m.rejected().status_wrong_run(), want_side.status_wrong_run());
  EXPECT_EQ(m.actors_alive(), 1u) << "another run's heartbeat counted as an actor";
  EXPECT_EQ(m.env_steps(), static_cast<int64_t>(64 * m.update()));

  const ActorStatus a = listener.actor(0);
  uint64_t weights_unparsable = 0, run_unparsable = 0;
  for (const auto& [s, p] : weights) weights_unparsable += p.empty() || !PolicyWeights().ParseFromString(p);
  for (const auto& [s, p] : run_configs) run_unparsable += p.empty() || !RunConfig().ParseFromString(p);
  EXPECT_EQ(a.weights_unparsable(), weights_unparsable);
  EXPECT_EQ(a.weights_rejected(), weights.size() - weights_unparsable);
  EXPECT_EQ(a.run_config_unparsable(), run_unparsable);
  EXPECT_EQ(a.run_config_rejected(), 1 + run_configs.size() - run_unparsable);  // + the impostor's before joining
  EXPECT_LT(a.policy_version(), 1000000u) << "the actor loaded weights that were not the learner's";
  EXPECT_GT(a.policy_version(), before_actor_garbage) << "the actor stopped taking the learner's weights";

  // Memory: the 2 GB and 2^63 claims allocated nothing of the kind; what noise cost is bounded.
  const int64_t learner_rss = testing::StatusKb(learner, "VmRSS"), actor_rss = testing::StatusKb(actor, "VmRSS");
  const int64_t learner_hwm = testing::StatusKb(learner, "VmHWM"), actor_hwm = testing::StatusKb(actor, "VmHWM");
  std::cout << "[ figures  ] VmRSS kB learner " << learner_rss0 << " -> " << learner_rss << " (peak " << learner_hwm
            << "), actor " << actor_rss0 << " -> " << actor_rss << " (peak " << actor_hwm << ")\n";
  // (Measured: 22 -> 27 MB, peak 36, learner; 19 -> 30 MB actor; a 4 MB payload is the largest.)
  // Under AddressSanitizer freed blocks stay resident in its quarantine (256 MB by design), so
  // the bound is asserted by the Release build only; the sanitizer build checks for leaks.
#ifndef __SANITIZE_ADDRESS__
  EXPECT_LT(learner_hwm - learner_rss0, 128 * 1024);
  EXPECT_LT(actor_hwm - actor_rss0, 128 * 1024);
  EXPECT_LT(learner_rss - learner_rss0, 64 * 1024);
  EXPECT_LT(actor_rss - actor_rss0, 64 * 1024);
#endif

  // And both stop in order when asked.
  testing::Stop(actor);
  kill(learner, SIGTERM);
  const int status = testing::WaitExit(learner, 30s);
  ASSERT_NE(status, -1) << logs();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << logs();
  // The counts are in the run's metrics.jsonl too (its last line: no garbage came after m).
  std::istringstream jsonl(testing::ReadText(dir / "runs" / run / "metrics.jsonl"));
  std::string line, last;
  while (std::getline(jsonl, line)) last = line;
  const RejectedInput logged = ParseMetricsLine(last, "metrics.jsonl's last line").rejected();
  EXPECT_EQ(logged.episode_bad_value(), want_side.episode_bad_value()) << last;
  EXPECT_EQ(logged.status_unparsable(), want_side.status_unparsable()) << last;
  EXPECT_EQ(logged.status_wrong_run(), want_side.status_wrong_run()) << last;
}

}  // namespace
}  // namespace qs

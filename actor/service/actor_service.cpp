#include "actor/service/actor_service.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <deque>
#include <memory>

#include "actor/env/batched_env.h"
#include "actor/service/actor_input.h"
#include "actor/service/rollout_collector.h"
#include "actor/world/scenario.h"
#include "common/config.h"
#include "common/host.h"
#include "common/io/crc32c.h"
#include "common/nn/network_config.h"
#include "common/nn/weights_io.h"
#include "common/transport/reader.h"
#include "common/transport/signal_shutdown.h"
#include "common/transport/writer.h"
#include "learner/ppo/rollout_chunk.h"
#include "proto/episode.pb.h"
#include "proto/status.pb.h"

namespace qs {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

}  // namespace

uint64_t ActorSeedBase(const SeedConfig& seeds, uint32_t actor_id) {
  return seeds.train_base() + (static_cast<uint64_t>(actor_id) << 32);
}

ActorService::ActorService(const ActorOptions& options, const TransportConfig& transport, Participant* participant)
    : opt_(options), transport_(transport), participant_(participant) {
  RequireRange("--envs", opt_.envs, 1, 1024);
  RequireRange("--threads", opt_.threads, 1, 256);
  RequireRange("--actor-id", static_cast<int64_t>(opt_.actor_id), int64_t{0}, int64_t{1000000});
}

void ActorService::Run() {
  const auto start = Clock::now();
  const std::string source = "actor-" + std::to_string(opt_.actor_id);
  Reader<RunConfig> run_reader(*participant_, kRunTopic, opt_.run_id, transport_);
  Reader<PolicyWeights> weights_reader(*participant_, kWeightsTopic, opt_.run_id, transport_);
  Writer<Heartbeat> status(*participant_, kStatusTopic, opt_.run_id, source, transport_);

  Heartbeat hb;
  hb.set_run_id(opt_.run_id);
  ActorStatus* st = hb.mutable_actor();
  st->set_actor_id(opt_.actor_id);
  st->set_host(HostName());
  st->set_pid(getpid());
  st->set_envs(opt_.envs);
  // Every heartbeat carries the current counters; they are updated where they change.
  uint64_t version = 0;
  int64_t env_steps = 0;
  uint64_t episodes_done = 0;
  ActorInput input(opt_.run_id);
  auto beat = [&](ProcessState state) {
    st->set_state(state);
    st->set_uptime_s(Seconds(start, Clock::now()));
    st->set_policy_version(version);
    st->set_env_steps(env_steps);
    st->set_chunks_sent(chunks_sent_);
    st->set_episodes_done(episodes_done);
    input.Fill(run_reader, weights_reader, st);
    status.Write(hb);
  };

  // 1. The run's configuration and the first weights, waiting quietly for a learner.
  spdlog::info("{} waiting for the learner of run '{}'", source, opt_.run_id);
  std::optional<RunConfig> joined;  // the first config from the learner that passes ActorInput's checks
  while (!joined) {
    beat(STATE_WAITING);
    if (run_reader.endpoint().Wait(std::chrono::seconds(1)) == WaitResult::kShutdown) return;
    joined = input.TakeRunConfig(run_reader);
  }
  const RunConfig cfg = *joined;
  const ScenarioConfig scenario = ResolveScenario(cfg.scenario());
  const nn::PolicyNetConfig net_cfg = nn::FromProto(cfg.network());
  nn::PolicyNet net(net_cfg);
  bool have_weights = false;
  while (!have_weights) {
    beat(STATE_WAITING);
    if (participant_->shutdown_requested()) return;
    if (!input.TakeWeights(weights_reader, &net, &version, &have_weights)) {
      // Wait for the next sample without taking it (TakeWeights takes).
      if (weights_reader.endpoint().Wait(std::chrono::seconds(1)) == WaitResult::kShutdown) return;
    }
  }
  spdlog::info("{} joined run '{}' at policy version {}: {} envs of {}", source, opt_.run_id, version, opt_.envs,
               scenario.has_preset() ? scenario.preset() : "custom");

  // 2. Envs, collector, writers.
  const int64_t L = cfg.ppo().seq_len();
  BatchedEnv envs(scenario, cfg.env(), opt_.envs, ActorSeedBase(cfg.seeds(), opt_.actor_id), opt_.threads - 1);
  RolloutCollector collector(&envs, &net, DeriveSeed(cfg.ppo().seed(), 0x1000 + opt_.actor_id));
  RolloutBatch batch;
  batch.Allocate(opt_.envs, L, L, net_cfg.image_size, net_cfg.action_vector_size, net_cfg.state_size());
  Writer<RolloutChunk> chunks(*participant_, kRolloutTopic, opt_.run_id, source, transport_);
  Writer<EpisodeSummary> episodes(*participant_, kEpisodeTopic, opt_.run_id, source, transport_);
  std::vector<uint64_t> chunk_index(opt_.envs, 0), episode_id(opt_.envs, 0);
  std::vector<EpisodeRecord> finished;
  RolloutChunk chunk;
  auto last_beat = Clock::now();
  int64_t steps_at_beat = 0;
  uint64_t logged_version = UINT64_MAX;  // weights last named in the debug log

  // 3. Act and publish until shutdown.
  while (!participant_->shutdown_requested()) {
    // No learner reading chunks (it stopped, crashed or is restarting): wait quietly instead of
    // producing experience nobody will train on.
    if (chunks.matched_readers() == 0) {
      spdlog::info("{}: no learner is reading; waiting", source);
      while (chunks.matched_readers() == 0) {
        beat(STATE_WAITING);
        if (!chunks.WaitForReaders(1, std::chrono::seconds(1)) && participant_->shutdown_requested()) return;
      }
      spdlog::info("{}: a learner is back", source);
    }
    input.TakeWeights(weights_reader, &net, &version, &have_weights);
    input.DrainRunConfigs(run_reader, cfg);
    const uint64_t acting_version = version;
    if (acting_version != logged_version) {
      // Debug only: the weights acting, by content, so that a test can tell which learner's
      // weights an actor uses (tests/integration/run_isolation_test.cpp).
      spdlog::debug("{} acting with weights v{} (crc32c {:08x})", source, acting_version,
                    crc32c::Value(net.params(), static_cast<size_t>(net.num_params()) * sizeof(float)));
      logged_version = acting_version;
    }
    finished.clear();
    collector.Collect(&batch, &finished);
    env_steps += opt_.envs * L;
    // Ids of the episodes that ended in this batch, per env in the order they ended (the order of
    // `finished`), so that each EpisodeSummary names its episode as the chunks do.
    std::vector<std::deque<uint64_t>> ended(opt_.envs);
    for (int e = 0; e < opt_.envs; ++e) {
      ChunkFromBatchRow(batch, e, &chunk);
      chunk.set_run_id(opt_.run_id);
      chunk.set_actor_id(opt_.actor_id);
      chunk.set_env_id(e);
      chunk.set_chunk_index(chunk_index[e]++);
      chunk.set_policy_version(acting_version);
      for (int64_t t = 0; t < L; ++t) {
        const int64_t r = batch.row(e, t);
        if (t > 0 && batch.episode_start[r]) ++episode_id[e];
        chunk.add_episode_ids(episode_id[e]);
        if (batch.terminated[r] || batch.truncated[r]) ended[e].push_back(episode_id[e]);
      }
      if (batch.terminated[batch.row(e, L - 1)] || batch.truncated[batch.row(e, L - 1)]) ++episode_id[e];
      while (!chunks.Write(chunk)) {  // queue full: the learner is busy or gone; wait, never drop
        if (participant_->shutdown_requested()) return;
        beat(STATE_WAITING);
      }
      ++chunks_sent_;
    }
    for (const EpisodeRecord& rec : finished) {
      EpisodeSummary s;
      s.set_run_id(opt_.run_id);
      s.set_actor_id(opt_.actor_id);
      s.set_env_id(rec.env);
      if (!ended[rec.env].empty()) {
        s.set_episode_id(ended[rec.env].front());
        ended[rec.env].pop_front();
      }
      s.set_seed(rec.seed);
      s.set_policy_version(acting_version);
      s.set_steps(rec.steps);
      s.set_episode_return(static_cast<float>(rec.episode_return));
      s.set_success(rec.success);
      s.set_success_step(rec.success_step);
      s.set_final_entropy(static_cast<float>(rec.final_entropy));
      s.set_invalid_actions(rec.invalid_actions);
      for (const Pose& p : rec.poses) {
        PoseSample* ps = s.add_poses();
        ps->set_x(p.position.x());
        ps->set_y(p.position.y());
        ps->set_z(p.position.z());
        ps->set_yaw(p.yaw);
      }
      episodes.Write(s);  // keep-last history: a slow monitor may miss old summaries, by design
      ++episodes_done;
    }
    const auto now = Clock::now();
    if (Seconds(last_beat, now) >= transport_.heartbeat_period_s()) {
      st->set_steps_per_s(static_cast<float>((env_steps - steps_at_beat) / std::max(1e-9, Seconds(last_beat, now))));
      beat(STATE_RUNNING);
      last_beat = now;
      steps_at_beat = env_steps;
    }
  }
  beat(STATE_STOPPING);
  chunks.WaitForAcks(std::chrono::seconds(2));
  ExitAfter(std::chrono::seconds(5), 0);  // nothing left to send; the DDS teardown must not hang us
}

}  // namespace qs

#include "actor/service/actor_service.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <algorithm>
#include <memory>
#include <optional>
#include <vector>

#include "actor/env/batched_env.h"
#include "actor/service/actor_input.h"
#include "actor/service/rollout_collector.h"
#include "actor/service/rollout_messages.h"
#include "common/config/scenario.h"
#include "common/config/text_config.h"
#include "common/host.h"
#include "common/io/crc32c.h"
#include "common/nn/network_config.h"
#include "common/nn/policy_net.h"
#include "common/nn/weights_io.h"
#include "common/rollout/rollout_chunk.h"
#include "common/transport/reader.h"
#include "common/transport/signal_shutdown.h"
#include "common/transport/writer.h"
#include "proto/config.pb.h"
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

// The state of one Run(): the endpoints and heartbeat from the start, the run's network once
// joined, the envs and the chunk writers once acting.
struct ActorService::Loop {
  Loop(ActorService* service);

  void Beat(ProcessState state);
  bool Join();            // the run's config and first weights; false on shutdown
  bool WaitForLearner();  // false on shutdown
  bool Publish();         // the batch's chunks and summaries; false on shutdown
  void BeatIfDue();

  ActorService& svc;
  const ActorOptions& opt;
  Participant& participant;
  const Clock::time_point start = Clock::now();
  const std::string source;
  Reader<RunConfig> run_reader;
  Reader<PolicyWeights> weights_reader;
  Writer<Heartbeat> status;
  Heartbeat hb;
  ActorStatus* st;
  ActorInput input;
  // Every heartbeat carries the current counters; they are updated where they change.
  uint64_t version = 0;
  int64_t env_steps = 0;
  uint64_t episodes_done = 0;
  // Set by Join.
  RunConfig cfg;
  ScenarioConfig scenario;
  std::unique_ptr<nn::PolicyNet> net;
  bool have_weights = false;
  // Acting.
  std::vector<FinishedEpisode> finished;
  std::vector<RolloutChunk> out_chunks;
  std::vector<EpisodeSummary> out_episodes;
  std::unique_ptr<Writer<RolloutChunk>> chunks;
  std::unique_ptr<Writer<EpisodeSummary>> episodes;
  Clock::time_point last_beat = start;
  int64_t steps_at_beat = 0;
};

ActorService::Loop::Loop(ActorService* service)
    : svc(*service), opt(service->opt_), participant(*service->participant_),
      source("actor-" + std::to_string(opt.actor_id)),
      run_reader(participant, kRunTopic, opt.run_id, service->transport_),
      weights_reader(participant, kWeightsTopic, opt.run_id, service->transport_),
      status(participant, kStatusTopic, opt.run_id, source, service->transport_), st(hb.mutable_actor()),
      input(opt.run_id) {
  hb.set_run_id(opt.run_id);
  st->set_actor_id(opt.actor_id);
  st->set_host(HostName());
  st->set_pid(getpid());
  st->set_envs(opt.envs);
}

void ActorService::Loop::Beat(ProcessState state) {
  st->set_state(state);
  st->set_uptime_s(Seconds(start, Clock::now()));
  st->set_policy_version(version);
  st->set_env_steps(env_steps);
  st->set_chunks_sent(svc.chunks_sent_);
  st->set_episodes_done(episodes_done);
  input.Fill(run_reader, weights_reader, st);
  (void)status.Write(hb);  // keep-last topic: never waits for a full queue; a lost beat is made up by the next
}

bool ActorService::Loop::Join() {
  spdlog::info("{} waiting for the learner of run '{}'", source, opt.run_id);
  std::optional<RunConfig> joined;  // the first config from the learner that passes ActorInput's checks
  while (!joined) {
    Beat(STATE_WAITING);
    if (run_reader.endpoint().Wait(std::chrono::seconds(1)) == WaitResult::kShutdown) return false;
    joined = input.TakeRunConfig(run_reader);
  }
  cfg = *joined;
  scenario = ResolveScenario(cfg.scenario());
  net = std::make_unique<nn::PolicyNet>(nn::FromProto(cfg.network()));
  while (!have_weights) {
    Beat(STATE_WAITING);
    if (participant.shutdown_requested()) return false;
    if (!input.TakeWeights(weights_reader, net.get(), &version, &have_weights)) {
      // Wait for the next sample without taking it (TakeWeights takes).
      if (weights_reader.endpoint().Wait(std::chrono::seconds(1)) == WaitResult::kShutdown) return false;
    }
  }
  spdlog::info("{} joined run '{}' at policy version {}: {} envs of {}", source, opt.run_id, version, opt.envs,
               scenario.has_preset() ? scenario.preset() : "custom");
  return true;
}

// No learner reading chunks (it stopped, crashed or is restarting): wait quietly instead of
// producing experience nobody will train on.
bool ActorService::Loop::WaitForLearner() {
  if (chunks->matched_readers() > 0) return true;
  spdlog::info("{}: no learner is reading; waiting", source);
  while (chunks->matched_readers() == 0) {
    Beat(STATE_WAITING);
    if (!chunks->WaitForReaders(1, std::chrono::seconds(1)) && participant.shutdown_requested()) return false;
  }
  spdlog::info("{}: a learner is back", source);
  return true;
}

bool ActorService::Loop::Publish() {
  for (const RolloutChunk& chunk : out_chunks) {
    while (!chunks->Write(chunk)) {  // queue full: the learner is busy or gone; wait, never drop
      if (participant.shutdown_requested()) return false;
      Beat(STATE_WAITING);
    }
    ++svc.chunks_sent_;
  }
  for (const EpisodeSummary& s : out_episodes) {
    (void)episodes->Write(s);  // keep-last history: never waits; a slow monitor may miss old summaries, by design
    ++episodes_done;
  }
  return true;
}

void ActorService::Loop::BeatIfDue() {
  const auto now = Clock::now();
  if (Seconds(last_beat, now) < svc.transport_.heartbeat_period_s()) return;
  st->set_steps_per_s(static_cast<float>((env_steps - steps_at_beat) / std::max(1e-9, Seconds(last_beat, now))));
  Beat(STATE_RUNNING);
  last_beat = now;
  steps_at_beat = env_steps;
}

ActorService::~ActorService() = default;

void ActorService::Run() {
  loop_ = std::make_unique<Loop>(this);
  Loop& loop = *loop_;
  if (!loop.Join()) return;
  const RunConfig& cfg = loop.cfg;
  const nn::PolicyNetConfig& net_cfg = loop.net->config();
  const int64_t L = cfg.ppo().seq_len();
  // The envs compute only the images the network reads (an ablated run is cheaper, not only blind).
  BatchedEnv envs(loop.scenario, cfg.env(), opt_.envs, ActorSeedBase(cfg.seeds(), opt_.actor_id), opt_.threads - 1,
                  net_cfg.inputs);
  RolloutCollector collector(&envs, loop.net.get(), DeriveSeed(cfg.ppo().seed(), 0x1000 + opt_.actor_id));
  RolloutBatch batch;
  batch.Allocate(opt_.envs, L, L, net_cfg.image_size, net_cfg.action_vector_size, net_cfg.state_size(),
                 net_cfg.inputs.channels());
  loop.chunks = std::make_unique<Writer<RolloutChunk>>(*participant_, kRolloutTopic, opt_.run_id, loop.source, transport_);
  loop.episodes =
      std::make_unique<Writer<EpisodeSummary>>(*participant_, kEpisodeTopic, opt_.run_id, loop.source, transport_);
  RolloutMessages messages(opt_.run_id, opt_.actor_id, opt_.envs, ObsEncodingOf(cfg.transport()));
  uint64_t logged_version = UINT64_MAX;  // weights last named in the debug log
  loop.last_beat = Clock::now();
  while (!participant_->shutdown_requested()) {
    if (!loop.WaitForLearner()) return;
    loop.input.TakeWeights(loop.weights_reader, loop.net.get(), &loop.version, &loop.have_weights);
    loop.input.DrainRunConfigs(loop.run_reader, cfg);
    const uint64_t acting_version = loop.version;
    if (acting_version != logged_version) {
      // Debug only: the weights acting, by content, so that a test can tell which learner's
      // weights an actor uses (tests/integration/run_isolation_test.cpp).
      spdlog::debug("{} acting with weights v{} (crc32c {:08x})", loop.source, acting_version,
                    crc32c::Value(loop.net->params(), static_cast<size_t>(loop.net->num_params()) * sizeof(float)));
      logged_version = acting_version;
    }
    loop.finished.clear();
    collector.Collect(&batch, &loop.finished);
    loop.env_steps += opt_.envs * L;
    messages.Build(batch, loop.finished, acting_version, &loop.out_chunks, &loop.out_episodes);
    if (!loop.Publish()) return;
    loop.BeatIfDue();
  }
  loop.Beat(STATE_STOPPING);
  // Best effort: chunks still unacknowledged after 2 s go with the process (the learner counts
  // the gap as lost), and stopping is not held up further.
  (void)loop.chunks->WaitForAcks(std::chrono::seconds(2));
}

}  // namespace qs

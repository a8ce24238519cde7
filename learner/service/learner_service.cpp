#include "learner/service/learner_service.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "common/config/run_config.h"
#include "common/config/text_config.h"
#include "common/host.h"
#include "common/nn/network_config.h"
#include "common/nn/policy_net.h"
#include "common/nn/weights_io.h"
#include "common/rollout/rollout_chunk.h"
#include "common/transport/reader.h"
#include "common/transport/topics.h"
#include "common/transport/writer.h"
#include "learner/ppo/ppo_updater.h"
#include "learner/replay/rollout_store.h"
#include "learner/service/chunk_intake.h"
#include "learner/service/metrics_log.h"
#include "learner/service/run_checkpoints.h"
#include "learner/service/run_folder.h"
#include "learner/service/side_input.h"
#include "learner/service/validation_results.h"
#include "proto/episode.pb.h"
#include "proto/metrics.pb.h"
#include "proto/status.pb.h"
#include "proto/weights.pb.h"

namespace qs {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

}  // namespace

// What one Run() holds, built in the order of its members: the run folder, the network and its
// updater (restored on resume), the logs and the recorder, then the DDS endpoints, then the
// chunk intake and the counters of the side topics.
struct LearnerService::Loop {
  Loop(const LearnerOptions& o, Participant* p);

  bool TakeChunks();  // false once shutdown is requested
  void TakeSideTopics();
  void Heartbeat(ProcessState state);
  void BeatIfDue(bool idle);
  void UpdateAndReport();
  TrainingMetrics Metrics(const UpdateStats& s, Clock::time_point now);
  void Finish();

  const LearnerOptions& opt;
  const RunConfig& cfg;
  const TransportConfig& tc;
  const std::string& run;
  const Clock::time_point start = Clock::now();
  const RunFolder folder;
  const nn::PolicyNetConfig net_cfg;
  nn::PolicyNet net;
  PpoUpdater updater;
  RunCheckpoints checkpoints;
  int64_t update;
  MetricsLog log;
  std::optional<RolloutStore> recorder;
  Writer<RunConfig> run_writer;
  Writer<PolicyWeights> weights_writer;
  Writer<TrainingMetrics> metrics_writer;
  Writer<qs::Heartbeat> status_writer;
  Reader<RolloutChunk> chunk_reader;
  Reader<EpisodeSummary> episode_reader;
  Reader<qs::Heartbeat> status_reader;
  ChunkIntake intake;
  EpisodeWindow window;
  SideInputFilter side_filter;  // episodes and heartbeats of another run, NaN: counted, unused
  std::map<uint32_t, Clock::time_point> actor_seen;
  // The newest validation result reported (validation_results.h); those already there when the
  // learner starts (a resumed run's) were reported by the learner before.
  uint64_t validation_reported = 0;
  Clock::time_point last_beat = start - std::chrono::hours(1), last_update_end = start;
  int64_t steps_at_last_update = 0;
  std::vector<Received<RolloutChunk>> chunks;
  std::vector<Received<EpisodeSummary>> eps;
  std::vector<Received<qs::Heartbeat>> beats;
};

namespace {

int64_t BatchRows(const PpoConfig& ppo) { return static_cast<int64_t>(ppo.n_envs()) * ppo.n_steps() / ppo.seq_len(); }

// Where the run starts: resumed from its checkpoints, warm-started from a model folder (into a
// folder that must have no checkpoints yet), or at update 0.
int64_t StartingUpdate(const LearnerOptions& o, RunCheckpoints* checkpoints, PpoUpdater* updater) {
  if (o.warm_start.empty()) return checkpoints->Begin(o.resume, o.config.run_id(), updater);
  checkpoints->Begin(false, o.config.run_id(), updater);
  return RunCheckpoints::WarmStart(o.warm_start, updater);
}

}  // namespace

LearnerService::Loop::Loop(const LearnerOptions& o, Participant* p)
    : opt(o), cfg(o.config), tc(o.config.transport()), run(o.config.run_id()),
      folder(RunFolder::Create(o.run_dir, o.config)), net_cfg(nn::FromProto(o.config.network())), net(net_cfg),
      updater(o.config.ppo(), &net), checkpoints(folder, o.keep_checkpoints),
      update(StartingUpdate(o, &checkpoints, &updater)),
      log(folder, o.resume || !o.warm_start.empty() ? std::optional<int64_t>(updater.env_steps()) : std::nullopt),
      run_writer(*p, kRunTopic, run, "learner", tc), weights_writer(*p, kWeightsTopic, run, "learner", tc),
      metrics_writer(*p, kMetricsTopic, run, "learner", tc), status_writer(*p, kStatusTopic, run, "learner", tc),
      chunk_reader(*p, kRolloutTopic, run, tc), episode_reader(*p, kEpisodeTopic, run, tc),
      status_reader(*p, kStatusTopic, run, tc),
      intake(ChunkShapeOf(o.config), BatchRows(o.config.ppo()), tc.max_policy_lag(), !o.from_replay),
      side_filter(run) {
  // Chunks replayed from a store are stored already, in the run they came from: not again.
  if (cfg.storage().record_rollouts() && !opt.from_replay) {
    recorder.emplace(StoreOptionsFor(cfg, folder.rollouts(), "learner"));
  }
  if (const auto v = NewestValidationResult(folder.validation(), 0)) validation_reported = v->policy_version();
  // Keep-last, transient-local topics: a write replaces the previous sample and never waits for a
  // full queue (the false of Writer::Write only happens on keep-all topics such as qs/rollout).
  (void)run_writer.Write(cfg);
  (void)weights_writer.Write(nn::ToWeightsProto(net, updater.version()));
  spdlog::info("run '{}': published config and weights v{}; waiting for chunks", run, updater.version());
}

bool LearnerService::Loop::TakeChunks() {
  chunks.clear();
  // No more than the batch still needs: chunks taken past its end would be lost (the rest wait
  // in the reader's queue for the next batch).
  const size_t most = static_cast<size_t>(std::min<int64_t>(64, intake.needed()));
  if (chunk_reader.Take(&chunks, std::chrono::milliseconds(500), most) == WaitResult::kShutdown) return false;
  for (auto& rc : chunks) {
    // Recorded where it is accepted into the batch: the store holds exactly what the learner
    // trains on (plus a partial batch at a stop).
    if (intake.Offer(rc.message, updater.version(), rc.source) && recorder) recorder->AddChunk(rc.message);
    if (intake.full()) break;
  }
  return true;
}

// Episode summaries and heartbeats: taken between chunks and again right after an update (which
// takes seconds), so the metrics count the actors alive now.
void LearnerService::Loop::TakeSideTopics() {
  eps.clear();
  episode_reader.TakeAvailable(&eps, 256);
  for (const auto& e : eps) {
    if (!side_filter.Episode(e.message)) continue;
    window.Add(e.message);
    if (recorder) recorder->AddEpisode(e.message);
  }
  beats.clear();
  status_reader.TakeAvailable(&beats, 256);
  for (const auto& b : beats) {
    if (side_filter.Status(b.message) && b.message.has_actor()) actor_seen[b.message.actor().actor_id()] = Clock::now();
  }
}

void LearnerService::Loop::Heartbeat(ProcessState state) {
  qs::Heartbeat hb;
  hb.set_run_id(run);
  LearnerStatus* st = hb.mutable_learner();
  st->set_host(HostName());
  st->set_pid(getpid());
  st->set_state(state);
  st->set_policy_version(updater.version());
  st->set_update(update);
  st->set_env_steps(updater.env_steps());
  st->set_env_steps_per_s(static_cast<float>(updater.env_steps() / std::max(1e-9, Seconds(start, Clock::now()))));
  st->set_chunks_buffered(static_cast<uint32_t>(intake.filled()));
  st->set_uptime_s(Seconds(start, Clock::now()));
  (void)status_writer.Write(hb);  // keep-last: never waits; a lost beat is made up by the next
}

void LearnerService::Loop::BeatIfDue(bool idle) {
  if (Seconds(last_beat, Clock::now()) < tc.heartbeat_period_s()) return;
  Heartbeat(idle ? STATE_WAITING : STATE_RUNNING);
  last_beat = Clock::now();
}

TrainingMetrics LearnerService::Loop::Metrics(const UpdateStats& s, Clock::time_point now) {
  TrainingMetrics m;
  m.set_run_id(run);
  m.set_update(update);
  FillUpdateStats(s, &m);
  m.set_policy_version(updater.version());
  m.set_env_steps(updater.env_steps());
  m.set_wall_time_s(Seconds(start, now));
  m.set_env_steps_per_s(
      static_cast<float>((updater.env_steps() - steps_at_last_update) / std::max(1e-9, Seconds(last_update_end, now))));
  m.set_mean_policy_lag(intake.mean_lag());
  m.set_max_policy_lag(intake.max_lag());
  *m.mutable_dropped() = intake.dropped();
  m.mutable_dropped()->set_unparsable(chunk_reader.counters().unparsable + chunk_reader.counters().empty);
  side_filter.Fill(episode_reader.counters(), status_reader.counters(), m.mutable_rejected());
  window.Fill(m.mutable_episodes());
  if (recorder) {
    *m.mutable_recording() = recorder->status();
  } else {
    m.mutable_recording()->set_enabled(false);
  }
  uint32_t alive = 0;
  for (const auto& [id, seen] : actor_seen) alive += Seconds(seen, now) < tc.liveliness_lease_s();
  m.set_actors_alive(alive);
  if (const auto v = NewestValidationResult(folder.validation(), validation_reported)) {
    *m.mutable_validation() = *v;
    validation_reported = v->policy_version();
  }
  return m;
}

// A full batch: one PPO update, then the new weights, the metrics and maybe a checkpoint.
void LearnerService::Loop::UpdateAndReport() {
  spdlog::info("update {}: training on {} chunks", update + 1, intake.rows());
  const UpdateStats s = updater.Update(intake.batch());
  ++update;
  spdlog::debug("update {} batch by actor: {}", update, intake.DescribeSources());
  if (s.skipped) spdlog::warn("update {} skipped, weights kept: {}", update, s.skip_reason);
  (void)weights_writer.Write(nn::ToWeightsProto(net, updater.version()));  // keep-last: never waits
  TakeSideTopics();
  const auto now = Clock::now();
  const TrainingMetrics m = Metrics(s, now);
  (void)metrics_writer.Write(m);  // keep-last history: never waits; a slow monitor misses old lines, not the log
  log.Write(m);
  spdlog::info("update {} v{}: {} env steps, return {:.2f}, success {:.2f}, H_mu {:.3f}, {:.0f} steps/s", update,
               updater.version(), updater.env_steps(), m.episodes().mean_return(), m.episodes().success_rate(),
               m.episodes().mean_final_entropy(), m.env_steps_per_s());
  if (update % opt.checkpoint_every == 0) checkpoints.Save(updater, cfg, update);
  window.Clear();
  intake.StartNextBatch();
  last_update_end = now;
  steps_at_last_update = updater.env_steps();
}

void LearnerService::Loop::Finish() {
  Heartbeat(STATE_CHECKPOINTING);
  checkpoints.Save(updater, cfg, update);
  if (recorder) {
    recorder->Finish();
    const RecordingStatus& r = recorder->status();
    spdlog::info("recorded {} chunks, {} episodes, {} bytes in {} files under {}{}", r.chunks(), r.episodes(), r.bytes(),
                 r.files_finished(), r.dir(), r.active() ? "" : " (stopped early: " + r.error() + ")");
  }
  Heartbeat(STATE_STOPPING);
  // Best effort before exiting: a reader that has not acknowledged the last weights or metrics
  // within 2 s reads them from the checkpoint and metrics.jsonl instead.
  (void)weights_writer.WaitForAcks(std::chrono::seconds(2));
  (void)metrics_writer.WaitForAcks(std::chrono::seconds(2));
  spdlog::info("run '{}' stopped after {} updates, {} env steps; checkpoint in {}", run, update, updater.env_steps(),
               checkpoints.dir());
}

LearnerService::LearnerService(const LearnerOptions& options, Participant* participant)
    : opt_(options), participant_(participant) {
  // The whole run config, as the actors will check it (actor_input.h): a config they would refuse
  // is refused here, before anyone waits on it.
  ValidateRunConfig(opt_.config);
  RequireRange("--checkpoint-every", opt_.checkpoint_every, 1, 1000000);
  RequireRange("--keep-checkpoints", opt_.keep_checkpoints, 1, 1000);
  if (opt_.resume && !opt_.warm_start.empty()) throw ConfigError("--warm-start: not with --resume (one or the other)");
}

LearnerService::~LearnerService() = default;

int64_t LearnerService::Run() {
  loop_ = std::make_unique<Loop>(opt_, participant_);
  Loop& loop = *loop_;
  while (loop.updater.env_steps() < opt_.config.ppo().total_steps()) {
    if (!loop.TakeChunks()) break;
    loop.TakeSideTopics();
    loop.BeatIfDue(loop.intake.filled() == 0 && loop.chunks.empty());
    if (loop.intake.full()) loop.UpdateAndReport();
  }
  loop.Finish();
  return loop.update;
}

}  // namespace qs

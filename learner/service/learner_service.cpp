#include "learner/service/learner_service.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "common/config.h"
#include "common/host.h"
#include "common/json.h"
#include "common/error.h"
#include "common/nn/network_config.h"
#include "common/nn/policy_net.h"
#include "common/nn/weights_io.h"
#include "common/transport/reader.h"
#include "common/transport/signal_shutdown.h"
#include "common/transport/transport_config.h"
#include "common/transport/writer.h"
#include "common/io/tensorboard.h"
#include "learner/checkpoint_store.h"
#include "learner/ppo/ppo_config.h"
#include "learner/ppo/ppo_updater.h"
#include "learner/ppo/rollout_chunk.h"
#include "learner/replay/rollout_store.h"
#include "learner/service/side_input.h"
#include "proto/episode.pb.h"
#include "proto/metrics.pb.h"
#include "proto/status.pb.h"

namespace qs {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// Whose chunks filled a batch, at which policy versions: one debug line per update, so that an
// operator (and the namespace test, tests/integration/netns_test.cpp) can see each actor's
// chunks being trained on, e.g. an actor that came back after its link was cut.
struct BatchSources {
  struct Actor {
    uint64_t chunks = 0, min_version = UINT64_MAX, max_version = 0;
  };
  std::map<uint32_t, Actor> by_actor;
  void Add(uint32_t actor, uint64_t version) {
    Actor& a = by_actor[actor];
    ++a.chunks;
    a.min_version = std::min(a.min_version, version);
    a.max_version = std::max(a.max_version, version);
  }
  // "actor 0: 3 chunks v4..v5; actor 1: 1 chunks v5..v5"
  std::string Describe() const {
    std::string out;
    for (const auto& [id, a] : by_actor) {
      out += (out.empty() ? "" : "; ") + std::string("actor ") + std::to_string(id) + ": " + std::to_string(a.chunks) +
             " chunks v" + std::to_string(a.min_version) + "..v" + std::to_string(a.max_version);
    }
    return out;
  }
};

// Episodes that ended since the last metrics message.
struct EpisodeWindow {
  uint32_t n = 0;
  double ret = 0, success = 0, entropy = 0, invalid = 0, steps = 0;
  void Add(const EpisodeSummary& s) {
    ++n;
    ret += s.episode_return();
    success += s.success();
    entropy += s.final_entropy();
    invalid += s.invalid_actions();
    steps += s.steps();
  }
  void Fill(EpisodeStats* out) const {
    out->set_episodes(n);
    if (n == 0) return;
    out->set_mean_return(static_cast<float>(ret / n));
    out->set_success_rate(static_cast<float>(success / n));
    out->set_mean_final_entropy(static_cast<float>(entropy / n));
    out->set_mean_invalid_actions(static_cast<float>(invalid / n));
    out->set_mean_steps(static_cast<float>(steps / n));
  }
};

std::string MetricsJson(const TrainingMetrics& m) {
  std::ostringstream os;
  os.precision(6);
  const auto& e = m.episodes();
  const auto& d = m.dropped();
  os << "{\"update\": " << m.update() << ", \"policy_version\": " << m.policy_version() << ", \"env_steps\": " << m.env_steps()
     << ", \"wall_time_s\": " << m.wall_time_s() << ", \"loss\": " << m.loss() << ", \"policy_loss\": " << m.policy_loss()
     << ", \"value_loss\": " << m.value_loss() << ", \"entropy\": " << m.entropy() << ", \"approx_kl\": " << m.approx_kl()
     << ", \"clip_fraction\": " << m.clip_fraction() << ", \"explained_variance\": " << m.explained_variance()
     << ", \"learning_rate\": " << m.learning_rate() << ", \"grad_norm\": " << m.grad_norm()
     << ", \"samples_per_s\": " << m.samples_per_s() << ", \"env_steps_per_s\": " << m.env_steps_per_s()
     << ", \"mean_policy_lag\": " << m.mean_policy_lag() << ", \"max_policy_lag\": " << m.max_policy_lag()
     << ", \"episodes\": " << e.episodes() << ", \"mean_return\": " << e.mean_return() << ", \"success_rate\": " << e.success_rate()
     << ", \"mean_final_entropy\": " << e.mean_final_entropy() << ", \"mean_invalid_actions\": " << e.mean_invalid_actions()
     << ", \"actors_alive\": " << m.actors_alive() << ", \"dropped\": {\"unparsable\": " << d.unparsable()
     << ", \"wrong_run\": " << d.wrong_run() << ", \"bad_shape\": " << d.bad_shape() << ", \"non_finite\": " << d.non_finite()
     << ", \"bad_value\": " << d.bad_value() << ", \"stale\": " << d.stale() << ", \"lost\": " << d.lost() << "}";
  const RejectedInput& x = m.rejected();
  os << ", \"rejected\": {\"episode_unparsable\": " << x.episode_unparsable() << ", \"episode_wrong_run\": "
     << x.episode_wrong_run() << ", \"episode_bad_value\": " << x.episode_bad_value() << ", \"status_unparsable\": "
     << x.status_unparsable() << ", \"status_wrong_run\": " << x.status_wrong_run() << "}";
  const RecordingStatus& r = m.recording();
  os << ", \"recording\": {\"enabled\": " << (r.enabled() ? "true" : "false") << ", \"active\": "
     << (r.active() ? "true" : "false") << ", \"chunks\": " << r.chunks() << ", \"episodes\": " << r.episodes()
     << ", \"bytes\": " << r.bytes() << ", \"files_finished\": " << r.files_finished()
     << ", \"error\": " << JsonQuote(r.error()) << "}}";
  return os.str();
}

}  // namespace

LearnerService::LearnerService(const LearnerOptions& options, Participant* participant)
    : opt_(options), participant_(participant) {
  ValidateRunId(opt_.config.run_id());
  ValidatePpo(opt_.config.ppo());
  ValidateTransport(opt_.config.transport());
  nn::FromProto(opt_.config.network());
  RequireRange("--checkpoint-every", opt_.checkpoint_every, 1, 1000000);
  RequireRange("--keep-checkpoints", opt_.keep_checkpoints, 1, 1000);
  ValidateStorage(opt_.config.storage());
}

int64_t LearnerService::Run() {
  const RunConfig& cfg = opt_.config;
  const TransportConfig& tc = cfg.transport();
  const PpoConfig& ppo = cfg.ppo();
  const std::string& run = cfg.run_id();
  const auto start = Clock::now();

  std::error_code ec;
  std::filesystem::create_directories(opt_.run_dir + "/checkpoints", ec);
  if (ec) throw IoError("cannot create " + opt_.run_dir + "/checkpoints: " + ec.message());
  {
    std::ofstream out(opt_.run_dir + "/config.pbtxt");
    out << ToTextConfig(cfg);
    if (!out) throw IoError("cannot write " + opt_.run_dir + "/config.pbtxt");
  }
  std::ofstream metrics_log(opt_.run_dir + "/metrics.jsonl", std::ios::app);
  if (!metrics_log) throw IoError("cannot write " + opt_.run_dir + "/metrics.jsonl");
  const std::string weights_path = opt_.run_dir + "/checkpoints/weights.pb";

  const nn::PolicyNetConfig net_cfg = nn::FromProto(cfg.network());
  nn::PolicyNet net(net_cfg);
  PpoUpdater updater(ppo, &net);
  CheckpointStore store(opt_.run_dir + "/checkpoints", opt_.keep_checkpoints);
  int64_t update = 0;
  if (opt_.resume) {
    std::vector<std::string> skipped;
    const auto loaded = store.LoadLatest(&net.layout(), &skipped);
    for (const auto& s : skipped) spdlog::warn("skipped checkpoint {}", s);
    if (!loaded) throw IoError("--resume: no usable checkpoint in " + store.dir());
    update = Restore(loaded->checkpoint, &updater).update_count;
    spdlog::info("resumed from {}: policy v{}, update {}, {} env steps", loaded->path, updater.version(), update,
                 updater.env_steps());
  } else if (!store.List().empty()) {
    throw ConfigError("run '" + cfg.run_id() + "' already has checkpoints in " + store.dir() +
                      ": pass --resume to continue it, or choose another --run");
  }
  io::TensorBoardWriter tb(opt_.run_dir + "/tb");
  if (opt_.resume) tb.AddSessionStart(updater.env_steps());
  // Chunks replayed from a store are stored already, in the run they came from: not again.
  std::optional<RolloutStore> recorder;
  if (cfg.storage().record_rollouts() && !opt_.from_replay) {
    recorder.emplace(RolloutStoreOptions{opt_.run_dir + "/rollouts",
                                         static_cast<uint64_t>(cfg.storage().rotate_mb()) << 20, "learner", cfg});
  }
  auto save = [&] {
    store.Save(updater, cfg, LearnerState{update, std::nullopt});
    nn::SaveWeightsFile(weights_path, nn::ToWeightsProto(net, updater.version()));
  };

  Writer<RunConfig> run_writer(*participant_, kRunTopic, run, "learner", tc);
  Writer<PolicyWeights> weights_writer(*participant_, kWeightsTopic, run, "learner", tc);
  Writer<TrainingMetrics> metrics_writer(*participant_, kMetricsTopic, run, "learner", tc);
  Writer<Heartbeat> status_writer(*participant_, kStatusTopic, run, "learner", tc);
  Reader<RolloutChunk> chunk_reader(*participant_, kRolloutTopic, run, tc);
  Reader<EpisodeSummary> episode_reader(*participant_, kEpisodeTopic, run, tc);
  Reader<Heartbeat> status_reader(*participant_, kStatusTopic, run, tc);
  run_writer.Write(cfg);
  weights_writer.Write(nn::ToWeightsProto(net, updater.version()));
  spdlog::info("run '{}': published config and weights v{}; waiting for chunks", run, updater.version());

  const int64_t L = ppo.seq_len();
  const int64_t rows = static_cast<int64_t>(ppo.n_envs()) * ppo.n_steps() / L;
  RolloutBatch batch;
  batch.Allocate(rows, L, L, net_cfg.image_size, net_cfg.action_vector_size, net_cfg.state_size());
  const ChunkShape shape{run, L, net_cfg.image_size, net_cfg.action_vector_size, net_cfg.state_size(), net_cfg.n_actions};

  TrainingMetrics metrics;
  DroppedChunks& dropped = *metrics.mutable_dropped();
  EpisodeWindow window;
  SideInputFilter side_filter(run);  // episodes and heartbeats of another run, NaN: counted, unused
  std::map<std::pair<uint32_t, uint32_t>, uint64_t> next_chunk;  // (actor, env) -> expected index
  std::map<uint32_t, Clock::time_point> actor_seen;
  int64_t filled = 0;
  BatchSources batch_sources;
  double lag_sum = 0;
  uint32_t lag_max = 0;
  auto last_beat = Clock::now() - std::chrono::hours(1);
  auto last_update_end = start;
  int64_t steps_at_last_update = 0;
  std::vector<Received<RolloutChunk>> chunks;
  std::vector<Received<EpisodeSummary>> eps;
  std::vector<Received<Heartbeat>> beats;
  std::string detail;

  // Episode summaries and heartbeats: taken between chunks and again right after an update (which
  // takes seconds), so the metrics count the actors alive now.
  auto take_side_topics = [&] {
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
  };
  auto heartbeat = [&](ProcessState state) {
    Heartbeat hb;
    hb.set_run_id(run);
    LearnerStatus* st = hb.mutable_learner();
    st->set_host(HostName());
    st->set_pid(getpid());
    st->set_state(state);
    st->set_policy_version(updater.version());
    st->set_update(update);
    st->set_env_steps(updater.env_steps());
    st->set_env_steps_per_s(static_cast<float>(updater.env_steps() / std::max(1e-9, Seconds(start, Clock::now()))));
    st->set_chunks_buffered(static_cast<uint32_t>(filled));
    st->set_uptime_s(Seconds(start, Clock::now()));
    status_writer.Write(hb);
  };

  while (updater.env_steps() < ppo.total_steps()) {
    chunks.clear();
    // No more than the batch still needs: chunks taken past its end would be lost (the rest wait
    // in the reader's queue for the next batch).
    const WaitResult w = chunk_reader.Take(&chunks, std::chrono::milliseconds(500), static_cast<size_t>(std::min<int64_t>(64, rows - filled)));
    if (w == WaitResult::kShutdown) break;
    for (auto& rc : chunks) {
      const RolloutChunk& c = rc.message;
      const ChunkProblem problem = CheckChunk(c, shape, &detail);
      switch (problem) {
        case ChunkProblem::kNone: break;
        case ChunkProblem::kWrongRun: dropped.set_wrong_run(dropped.wrong_run() + 1); break;
        case ChunkProblem::kBadShape: dropped.set_bad_shape(dropped.bad_shape() + 1); break;
        case ChunkProblem::kNonFinite: dropped.set_non_finite(dropped.non_finite() + 1); break;
        case ChunkProblem::kBadValue: dropped.set_bad_value(dropped.bad_value() + 1); break;
      }
      if (problem != ChunkProblem::kNone) {
        spdlog::debug("dropped chunk from {}: {} ({})", rc.source, ChunkProblemName(problem), detail);
        continue;
      }
      auto& expected = next_chunk[{c.actor_id(), c.env_id()}];
      if (c.chunk_index() > expected) dropped.set_lost(dropped.lost() + (c.chunk_index() - expected));
      expected = c.chunk_index() + 1;
      if (!opt_.from_replay && (c.policy_version() > updater.version() ||
                                updater.version() - c.policy_version() > static_cast<uint64_t>(tc.max_policy_lag()))) {
        dropped.set_stale(dropped.stale() + 1);
        continue;
      }
      // Replayed chunks may come from versions this learner never had (another run's future).
      const uint32_t lag = c.policy_version() > updater.version() ? 0 : static_cast<uint32_t>(updater.version() - c.policy_version());
      lag_sum += lag;
      lag_max = std::max(lag_max, lag);
      // Recorded here, where it is accepted into the batch: the store holds exactly what the
      // learner trains on (plus a partial batch at a stop).
      if (recorder) recorder->AddChunk(c);
      CopyChunkToBatchRow(c, filled++, &batch);
      batch_sources.Add(c.actor_id(), c.policy_version());
      if (filled == rows) break;
    }
    take_side_topics();
    if (Seconds(last_beat, Clock::now()) >= tc.heartbeat_period_s()) {
      heartbeat(filled == 0 && chunks.empty() ? STATE_WAITING : STATE_RUNNING);
      last_beat = Clock::now();
    }
    if (filled < rows) continue;

    // A full batch: one PPO update, then the new weights and the metrics.
    spdlog::info("update {}: training on {} chunks", update + 1, rows);
    const UpdateStats s = updater.Update(batch);
    ++update;
    spdlog::debug("update {} batch by actor: {}", update, batch_sources.Describe());
    batch_sources = BatchSources{};
    if (s.skipped) spdlog::warn("update {} skipped, weights kept: {}", update, s.skip_reason);
    weights_writer.Write(nn::ToWeightsProto(net, updater.version()));
    take_side_topics();
    const auto now = Clock::now();
    metrics.set_run_id(run);
    metrics.set_update(update);
    metrics.set_policy_version(updater.version());
    metrics.set_env_steps(updater.env_steps());
    metrics.set_wall_time_s(Seconds(start, now));
    metrics.set_loss(static_cast<float>(s.loss));
    metrics.set_policy_loss(static_cast<float>(s.policy_loss));
    metrics.set_value_loss(static_cast<float>(s.value_loss));
    metrics.set_entropy(static_cast<float>(s.entropy));
    metrics.set_approx_kl(static_cast<float>(s.approx_kl));
    metrics.set_clip_fraction(static_cast<float>(s.clip_fraction));
    metrics.set_explained_variance(static_cast<float>(s.explained_variance));
    metrics.set_learning_rate(static_cast<float>(s.learning_rate));
    metrics.set_grad_norm(static_cast<float>(s.grad_norm));
    metrics.set_samples_per_s(static_cast<float>(s.samples_per_s));
    metrics.set_env_steps_per_s(
        static_cast<float>((updater.env_steps() - steps_at_last_update) / std::max(1e-9, Seconds(last_update_end, now))));
    metrics.set_mean_policy_lag(static_cast<float>(lag_sum / rows));
    metrics.set_max_policy_lag(lag_max);
    dropped.set_unparsable(chunk_reader.counters().unparsable + chunk_reader.counters().empty);
    side_filter.Fill(episode_reader.counters(), status_reader.counters(), metrics.mutable_rejected());
    window.Fill(metrics.mutable_episodes());
    if (recorder) {
      *metrics.mutable_recording() = recorder->status();
    } else {
      metrics.mutable_recording()->set_enabled(false);
    }
    uint32_t alive = 0;
    for (const auto& [id, seen] : actor_seen) alive += Seconds(seen, now) < tc.liveliness_lease_s();
    metrics.set_actors_alive(alive);
    metrics_writer.Write(metrics);
    metrics_log << MetricsJson(metrics) << "\n";
    metrics_log.flush();
    spdlog::info("update {} v{}: {} env steps, return {:.2f}, success {:.2f}, H_mu {:.3f}, {:.0f} steps/s", update,
                 updater.version(), updater.env_steps(), metrics.episodes().mean_return(),
                 metrics.episodes().success_rate(), metrics.episodes().mean_final_entropy(), metrics.env_steps_per_s());
    tb.AddScalars(updater.env_steps(), {{"loss/policy", metrics.policy_loss()},
                                        {"loss/value", metrics.value_loss()},
                                        {"loss/entropy", metrics.entropy()},
                                        {"ppo/approx_kl", metrics.approx_kl()},
                                        {"ppo/clip_fraction", metrics.clip_fraction()},
                                        {"ppo/explained_variance", metrics.explained_variance()},
                                        {"ppo/learning_rate", metrics.learning_rate()},
                                        {"ppo/grad_norm", metrics.grad_norm()},
                                        {"speed/env_steps_per_s", metrics.env_steps_per_s()},
                                        {"speed/samples_per_s", metrics.samples_per_s()},
                                        {"episode/return", metrics.episodes().mean_return()},
                                        {"episode/success_rate", metrics.episodes().success_rate()},
                                        {"episode/final_entropy", metrics.episodes().mean_final_entropy()},
                                        {"episode/invalid_actions", metrics.episodes().mean_invalid_actions()},
                                        {"actors/alive", static_cast<float>(metrics.actors_alive())},
                                        {"actors/mean_policy_lag", metrics.mean_policy_lag()}});
    if (update % opt_.checkpoint_every == 0) save();
    window = EpisodeWindow{};
    filled = 0;
    lag_sum = 0;
    lag_max = 0;
    last_update_end = now;
    steps_at_last_update = updater.env_steps();
  }
  heartbeat(STATE_CHECKPOINTING);
  save();
  if (recorder) {
    recorder->Finish();
    const RecordingStatus& r = recorder->status();
    spdlog::info("recorded {} chunks, {} episodes, {} bytes in {} files under {}{}", r.chunks(), r.episodes(), r.bytes(),
                 r.files_finished(), r.dir(), r.active() ? "" : " (stopped early: " + r.error() + ")");
  }
  heartbeat(STATE_STOPPING);
  weights_writer.WaitForAcks(std::chrono::seconds(2));
  metrics_writer.WaitForAcks(std::chrono::seconds(2));
  spdlog::info("run '{}' stopped after {} updates, {} env steps; checkpoint in {}", run, update, updater.env_steps(),
               store.dir());
  ExitAfter(std::chrono::seconds(5), 0);  // everything is saved; the DDS teardown must not hang us
  return update;
}

}  // namespace qs

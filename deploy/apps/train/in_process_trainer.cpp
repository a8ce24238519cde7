#include "deploy/apps/train/in_process_trainer.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "actor/env/batched_env.h"
#include "common/config/run_config.h"
#include "common/config/scenario.h"
#include "common/config/text_config.h"
#include "common/error.h"
#include "common/nn/network_config.h"
#include "common/nn/policy_net.h"
#include "common/nn/weights_io.h"
#include "actor/service/rollout_collector.h"
#include "learner/ppo/ppo_config.h"
#include "learner/ppo/ppo_updater.h"
#include "learner/service/metrics_log.h"
#include "learner/service/run_folder.h"

namespace qs {
namespace {

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

}  // namespace

void RunInProcessTraining(const TrainerOptions& opt, const std::function<void(const TrainerProgress&)>& progress) {
  const RunConfig& cfg = opt.config;
  ValidateRunConfig(cfg);
  const ScenarioConfig scenario = ResolveScenario(cfg.scenario());
  const nn::PolicyNetConfig net_cfg = nn::FromProto(cfg.network());
  RequireRange("--threads", opt.threads, 1, 256);
  RequireRange("--checkpoint-every", opt.checkpoint_every, 1, 1000000);

  const RunFolder folder = RunFolder::Create(opt.run_dir, cfg);
  MetricsLog log(folder, std::nullopt);

  const PpoConfig& ppo = cfg.ppo();
  BatchedEnv envs(scenario, cfg.env(), ppo.n_envs(), cfg.seeds().train_base(), opt.threads - 1, net_cfg.inputs);
  nn::PolicyNet net(net_cfg);
  PpoUpdater updater(ppo, &net);
  RolloutCollector collector(&envs, &net, DeriveSeed(ppo.seed(), 0xac7));
  RolloutBatch batch;
  batch.Allocate(ppo.n_envs(), ppo.n_steps(), ppo.seq_len(), net_cfg.image_size, net_cfg.action_vector_size,
                 net_cfg.state_size(), net_cfg.inputs.channels());
  const double start = Now();
  int64_t update = 0;
  std::vector<FinishedEpisode> finished;
  while (updater.env_steps() < ppo.total_steps()) {
    finished.clear();
    const double t0 = Now();
    collector.Collect(&batch, &finished);
    const UpdateStats s = updater.Update(batch);
    const double t1 = Now();
    ++update;
    // The learner's metrics, less what only a distributed run has (lag, drops, actors).
    TrainingMetrics m;
    m.set_run_id(cfg.run_id());
    m.set_update(update);
    FillUpdateStats(s, &m);
    m.set_wall_time_s(t1 - start);
    m.set_env_steps_per_s(static_cast<float>(batch.samples() / std::max(1e-9, t1 - t0)));
    EpisodeWindow window;
    for (const FinishedEpisode& e : finished)
      window.Add(e.episode_return, e.success, e.final_entropy, e.invalid_actions, e.steps);
    window.Fill(m.mutable_episodes());
    m.mutable_recording()->set_enabled(false);
    log.Write(m);
    if (s.skipped) spdlog::warn("update {} skipped: {}", update, s.skip_reason);
    if (update % opt.checkpoint_every == 0) nn::SaveWeightsFile(folder.weights(), nn::ToWeightsProto(net, s.version));
    if (progress) {
      TrainerProgress p;
      p.update = update;
      p.env_steps = s.env_steps;
      p.total_steps = ppo.total_steps();
      p.steps_per_s = s.env_steps / std::max(1e-9, t1 - start);
      p.episodes = static_cast<int>(window.count());
      p.mean_return = m.episodes().mean_return();
      p.success_rate = m.episodes().success_rate();
      p.final_entropy = window.count() ? m.episodes().mean_final_entropy() : 1.0;
      progress(p);
    }
  }
  nn::SaveWeightsFile(folder.weights(), nn::ToWeightsProto(net, updater.version()));
}

}  // namespace qs

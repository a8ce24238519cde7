#include "deploy/train/in_process_trainer.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "actor/env/batched_env.h"
#include "actor/world/scenario.h"
#include "common/config.h"
#include "common/error.h"
#include "common/nn/network_config.h"
#include "common/nn/policy_net.h"
#include "common/nn/weights_io.h"
#include "actor/service/rollout_collector.h"
#include "learner/ppo/ppo_config.h"
#include "learner/ppo/ppo_updater.h"

namespace qs {
namespace {

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

struct EpisodeMeans {
  int count = 0;
  double ret = 0, success = 0, entropy = 0, invalid = 0;
};

EpisodeMeans Summarise(const std::vector<EpisodeRecord>& eps) {
  EpisodeMeans m;
  m.count = static_cast<int>(eps.size());
  for (const auto& e : eps) {
    m.ret += e.episode_return;
    m.success += e.success;
    m.entropy += e.final_entropy;
    m.invalid += e.invalid_actions;
  }
  if (m.count) {
    m.ret /= m.count;
    m.success /= m.count;
    m.entropy /= m.count;
    m.invalid /= m.count;
  }
  return m;
}

}  // namespace

void RunInProcessTraining(const TrainerOptions& opt, const std::function<void(const TrainerProgress&)>& progress) {
  const RunConfig& cfg = opt.config;
  const ScenarioConfig scenario = ResolveScenario(cfg.scenario());
  ValidatePpo(cfg.ppo());
  const nn::PolicyNetConfig net_cfg = nn::FromProto(cfg.network());
  RequireRange("--threads", opt.threads, 1, 256);
  RequireRange("--checkpoint-every", opt.checkpoint_every, 1, 1000000);
  Require(cfg.seeds().train_base() >= cfg.seeds().eval_base() + cfg.seeds().eval_range(), "seeds.train_base",
          cfg.seeds().train_base(), "must lie above the evaluation range (seeds.eval_base + seeds.eval_range)");

  std::error_code ec;
  std::filesystem::create_directories(opt.run_dir + "/checkpoints", ec);
  if (ec) throw IoError("cannot create " + opt.run_dir + "/checkpoints: " + ec.message());
  {
    std::ofstream config_out(opt.run_dir + "/config.pbtxt");
    config_out << ToTextConfig(cfg);
    if (!config_out) throw IoError("cannot write " + opt.run_dir + "/config.pbtxt");
  }
  std::ofstream log(opt.run_dir + "/train.jsonl", std::ios::app);
  if (!log) throw IoError("cannot write " + opt.run_dir + "/train.jsonl");

  const PpoConfig& ppo = cfg.ppo();
  BatchedEnv envs(scenario, cfg.env(), ppo.n_envs(), cfg.seeds().train_base(), opt.threads - 1);
  nn::PolicyNet net(net_cfg);
  PpoUpdater updater(ppo, &net);
  RolloutCollector collector(&envs, &net, DeriveSeed(ppo.seed(), 0xac7));
  RolloutBatch batch;
  batch.Allocate(ppo.n_envs(), ppo.n_steps(), ppo.seq_len(), net_cfg.image_size, net_cfg.action_vector_size,
                 net_cfg.state_size());
  const std::string weights_path = opt.run_dir + "/checkpoints/weights.pb";
  const double start = Now();
  int64_t update = 0;
  std::vector<EpisodeRecord> finished;
  while (updater.env_steps() < ppo.total_steps()) {
    finished.clear();
    const double t0 = Now();
    collector.Collect(&batch, &finished);
    const double t1 = Now();
    const UpdateStats s = updater.Update(batch);
    const double t2 = Now();
    ++update;
    const EpisodeMeans m = Summarise(finished);
    std::ostringstream line;
    line.precision(6);
    line << "{\"update\": " << update << ", \"version\": " << s.version << ", \"env_steps\": " << s.env_steps
         << ", \"wall_s\": " << (t2 - start) << ", \"collect_s\": " << (t1 - t0) << ", \"update_s\": " << (t2 - t1)
         << ", \"skipped\": " << (s.skipped ? "true" : "false") << ", \"loss\": " << s.loss
         << ", \"policy_loss\": " << s.policy_loss << ", \"value_loss\": " << s.value_loss << ", \"entropy\": " << s.entropy
         << ", \"approx_kl\": " << s.approx_kl << ", \"clip_fraction\": " << s.clip_fraction
         << ", \"explained_variance\": " << s.explained_variance << ", \"grad_norm\": " << s.grad_norm
         << ", \"learning_rate\": " << s.learning_rate << ", \"samples_per_s\": " << s.samples_per_s
         << ", \"episodes\": " << m.count << ", \"mean_return\": " << m.ret << ", \"success_rate\": " << m.success
         << ", \"mean_final_entropy\": " << m.entropy << ", \"mean_invalid_actions\": " << m.invalid << "}";
    log << line.str() << "\n";
    log.flush();
    if (s.skipped) spdlog::warn("update {} skipped: {}", update, s.skip_reason);
    if (update % opt.checkpoint_every == 0) nn::SaveWeightsFile(weights_path, nn::ToWeightsProto(net, s.version));
    if (progress) {
      TrainerProgress p;
      p.update = update;
      p.env_steps = s.env_steps;
      p.total_steps = ppo.total_steps();
      p.steps_per_s = s.env_steps / std::max(1e-9, t2 - start);
      p.episodes = m.count;
      p.mean_return = m.ret;
      p.success_rate = m.success;
      p.final_entropy = m.entropy;
      progress(p);
    }
  }
  nn::SaveWeightsFile(weights_path, nn::ToWeightsProto(net, updater.version()));
}

}  // namespace qs

// qs-train: trains a policy on the local machine. Today: the in-process trainer (envs, network
// and PPO in one process, deploy/train/in_process_trainer.h); the distributed launcher (learner
// + N actors over DDS) will take over this binary.
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <iostream>

#include "common/cli.h"
#include "common/error.h"
#include "common/logging.h"
#include "deploy/train/in_process_trainer.h"

namespace qs {
namespace {

int Main(int argc, char** argv) {
  CommandLine cli("qs-train", "Trains the thesis's recurrent PPO policy in one process (envs + network + PPO).");
  cli.AddRunConfigFlags();
  cli.AddFlag("--steps", "N", "env steps to train for (overrides ppo.total_steps)");
  cli.AddFlag("--run", "NAME", "run id (overrides run_id); results go to runs/NAME/");
  cli.AddFlag("--runs-dir", "DIR", "where run folders live", "runs");
  cli.AddFlag("--threads", "N", "env-stepping threads", std::to_string(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN))));
  cli.AddFlag("--checkpoint-every", "N", "save the weights every N updates", "10");
  cli.AddFlag("--log-level", "LEVEL", "trace|debug|info|warn|error|off", "info");
  cli.Parse(argc, argv);
  if (cli.help()) {
    std::cout << cli.Usage();
    return 0;
  }
  SetupLogging("qs-train", cli.Get("--log-level"));
  TrainerOptions opt;
  opt.config = cli.LoadRunConfig();
  if (cli.Has("--run")) opt.config.set_run_id(cli.Get("--run"));
  if (cli.Has("--steps")) opt.config.mutable_ppo()->set_total_steps(static_cast<int64_t>(cli.GetU64("--steps")));
  opt.run_dir = cli.Get("--runs-dir") + "/" + opt.config.run_id();
  opt.threads = cli.GetInt("--threads");
  opt.checkpoint_every = cli.GetInt("--checkpoint-every");
  const bool tty = isatty(STDERR_FILENO);
  RunInProcessTraining(opt, [&](const TrainerProgress& p) {
    const double eta = p.steps_per_s > 0 ? (p.total_steps - p.env_steps) / p.steps_per_s : 0;
    std::fprintf(stderr, "%supdate %ld  env steps %ld/%ld  %.0f steps/s  episodes %d  return %.2f  success %.2f  H_mu %.3f  ETA %.0f s%s",
                 tty ? "\r" : "", static_cast<long>(p.update), static_cast<long>(p.env_steps), static_cast<long>(p.total_steps),
                 p.steps_per_s, p.episodes, p.mean_return, p.success_rate, p.final_entropy, eta, tty ? "   " : "\n");
  });
  std::fprintf(stderr, "\ndone: %s/train.jsonl, %s/checkpoints/weights.pb\n", opt.run_dir.c_str(), opt.run_dir.c_str());
  return 0;
}

}  // namespace
}  // namespace qs

int main(int argc, char** argv) { return qs::RunMain("qs-train", qs::Main, argc, argv); }

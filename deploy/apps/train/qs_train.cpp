// qs-train: trains a policy on this machine.
//
//   qs-train [--config F] [--set k=v]... [--env-steps N] [--actors N] [--envs K]
//       one qs-learner and N qs-actor child processes over loopback DDS, supervised
//       (deploy/apps/train/launcher.h): the README's run command.
//   qs-train --in-process ...
//       envs, network and PPO in one process, no transport (deploy/apps/train/in_process_trainer.h).
#include <signal.h>
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <filesystem>

#include "common/cli.h"
#include "common/config/run_config.h"
#include "common/config/text_config.h"
#include "common/error.h"
#include "common/host.h"
#include "common/logging.h"
#include "common/nn/network_config.h"
#include "common/transport/transport_config.h"
#include "common/transport/transport_flags.h"
#include "deploy/apps/train/in_process_trainer.h"
#include "deploy/apps/train/launcher.h"

namespace qs {
namespace {

// The first run of a new user: 4 updates of the thesis's batch, a few minutes on two cores.
constexpr int64_t kDefaultSteps = 4 * 16 * 512;

int Main(int argc, char** argv) {
  // Block SIGINT/SIGTERM before any thread exists: the launcher waits for them itself and
  // forwards them to the learner first.
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);

  const long cores = std::max(1L, sysconf(_SC_NPROCESSORS_ONLN));
  CommandLine cli("qs-train", "Trains the thesis's recurrent PPO policy: a learner and N actors on loopback DDS.");
  cli.AddRunConfigFlags();
  cli.AddFlag("--env-steps", "N", "env steps to train for, overriding ppo.total_steps (a first run of 4 updates unless given)",
              std::to_string(kDefaultSteps));
  cli.AddFlag("--run", "NAME", "run id (overrides run_id); results go to <runs-dir>/NAME/");
  cli.AddFlag("--runs-dir", "DIR", "where run folders live", "runs");
  cli.AddFlag("--actors", "N", "actor processes (unless given: one per spare core)");
  cli.AddFlag("--envs", "K", "envs per actor (default: ppo.n_envs spread over the actors)");
  cli.AddFlag("--nice", "N", "niceness of the actors it starts (0..19); the learner stays at 0, so that its update comes first on shared cores", "10");
  cli.AddFlag("--seed", "S", "the run's seeds: network.init_seed and ppo.seed S, seeds.train_base S x 1000000");
  cli.AddFlag("--checkpoint-every", "N", "save the weights every N updates", "10");
  cli.AddFlag("--keep-checkpoints", "N", "checkpoints kept, the newest (more: to evaluate them after the run)", "5");
  cli.AddFlag("--eval-every", "N", "evaluate every N updates' checkpoint on the validation worlds (seeds.validation_base..) "
              "at niceness 19 and keep the best policy in <run>/best/; a multiple of --checkpoint-every (0: never)", "0");
  cli.AddFlag("--eval-episodes", "N", "with --eval-every: episodes per evaluation", "50");
  cli.AddSwitch("--eval-argmax", "with --eval-every: evaluate by argmax (default: sampled, the headline mode)");
  cli.AddSwitch("--resume", "continue run --run from its newest checkpoint, with its saved config unless --config is given");
  cli.AddFlag("--warm-start", "DIR", "start the run from a model folder (models/NAME: weights, progress, config unless --config)");
  cli.AddSwitch("--in-process", "envs, network and PPO in one process, no DDS");
  cli.AddFlag("--threads", "N", "with --in-process: env-stepping threads (unless given: one per core)");
  cli.AddLogLevelFlag();
  cli.AddSwitch("--secure",
                "DDS Security: make the run's keystore (<runs-dir>/NAME/keystore, or --keystore) with qs-keys and "
                "start every child with its own identity");
  AddTransportFlags(&cli);
  if (!cli.ParseUnlessHelp(argc, argv)) return 0;
  SetupLogging("qs-train", cli.Get("--log-level"));
  const bool resume = cli.GetSwitch("--resume");
  const std::string warm_start = cli.Get("--warm-start");
  RunConfig cfg = resume                ? cli.LoadRunConfigToResume()
                  : !warm_start.empty() ? cli.LoadRunConfigOr(warm_start + "/config.pbtxt")
                                        : cli.LoadRunConfig();
  if (cli.Has("--run")) cfg.set_run_id(cli.Get("--run"));
  // A second run of the same preset gets a name of its own instead of the learner's refusal to
  // overwrite: only when the user named no run (a named run that exists is still refused).
  if (!cli.Given("--run") && !resume) {
    const std::string taken = cfg.run_id();
    cfg.set_run_id(FreshRunId(cli.Get("--runs-dir"), taken));
    if (cfg.run_id() != taken) {
      std::fprintf(stderr, "qs-train: run '%s' already has checkpoints; this run is '%s' (--run %s --resume continues the other)\n",
                   taken.c_str(), cfg.run_id().c_str(), taken.c_str());
    }
  }
  if (cli.Has("--seed")) {
    // One number for the three streams a run has, as --seed does in SB3 and CleanRL. The training
    // worlds of seed S start at S x 10^6: disjoint from another seed's for any run up to 10^6
    // episodes, and above the evaluation range.
    const uint64_t seed = cli.GetU64("--seed");
    RequireRange<uint64_t>("--seed", seed, 1, 1000000);
    cfg.mutable_network()->set_init_seed(seed);
    cfg.mutable_ppo()->set_seed(seed);
    cfg.mutable_seeds()->set_train_base(seed * 1000000);
  }
  // A resumed or warm-started run keeps its budget unless --env-steps says otherwise.
  if ((!resume && warm_start.empty()) || cli.Given("--env-steps")) cfg.mutable_ppo()->set_total_steps(static_cast<int64_t>(cli.GetU64("--env-steps")));
  ApplyTransportFlags(cli, cfg.mutable_transport());
  // Refused here, in one line, rather than by the children it would start (whose errors reach
  // the user only through qs-train's own report and their log files).
  ValidateRunConfig(cfg);
  // Machine-dependent defaults, computed here rather than printed by --help.
  const int actors = cli.Has("--actors") ? cli.GetInt("--actors") : static_cast<int>(std::max(1L, cores - 1));
  const int threads = cli.Has("--threads") ? cli.GetInt("--threads") : static_cast<int>(cores);
  RequireRange("--actors", actors, 1, 256);  // also: n_envs / actors below
  if (cli.Has("--envs")) RequireRange("--envs", cli.GetInt("--envs"), 1, 1024);
  RequireRange("--checkpoint-every", cli.GetInt("--checkpoint-every"), 1, 1000000);
  RequireRange("--keep-checkpoints", cli.GetInt("--keep-checkpoints"), 1, 1000);
  RequireRange("--threads", threads, 1, 256);

  if (resume && !cli.Given("--run")) throw ConfigError("--resume: name the run to continue with --run");
  if (resume && !warm_start.empty()) throw ConfigError("--warm-start: not with --resume (one or the other)");
  if (!warm_start.empty() && cli.GetSwitch("--in-process")) throw ConfigError("--warm-start: not with --in-process");
  if (cli.GetInt("--eval-every") != 0 && cli.GetSwitch("--in-process"))
    throw ConfigError("--eval-every: not with --in-process (it keeps no checkpoints to evaluate)");
  if (resume && cli.GetSwitch("--in-process")) throw ConfigError("--resume: not with --in-process (it keeps no checkpoints)");
  // --secure, --keystore DIR or $QS_KEYSTORE: every process of the run gets an identity of it.
  if (cli.Has("--identity")) throw ConfigError("--identity: qs-train gives each child its own (learner, actor-N)");
  std::string keystore = cli.Has("--keystore") ? cli.Get("--keystore") : "";
  if (keystore.empty() && getenv("QS_KEYSTORE") != nullptr) keystore = getenv("QS_KEYSTORE");
  if (keystore.empty() && cli.GetSwitch("--secure")) keystore = cli.Get("--runs-dir") + "/" + cfg.run_id() + "/keystore";
  if (!keystore.empty() && cli.GetSwitch("--in-process")) throw ConfigError("--secure: not with --in-process (no DDS)");
  if (cli.GetSwitch("--in-process")) {
    pthread_sigmask(SIG_UNBLOCK, &stop, nullptr);  // Ctrl-C ends it; the last checkpoint stays
    TrainerOptions opt;
    opt.config = cfg;
    opt.run_dir = cli.Get("--runs-dir") + "/" + cfg.run_id();
    opt.threads = threads;
    opt.checkpoint_every = cli.GetInt("--checkpoint-every");
    const bool tty = isatty(STDERR_FILENO);
    RunInProcessTraining(opt, [&](const TrainerProgress& p) {
      const double eta = p.steps_per_s > 0 ? (p.total_steps - p.env_steps) / p.steps_per_s : 0;
      std::fprintf(stderr, "%supdate %ld  env steps %ld/%ld  %.0f steps/s  episodes %d  return %.2f  success %.2f  H_mu %.3f  ETA %.0f s%s",
                   tty ? "\r" : "", static_cast<long>(p.update), static_cast<long>(p.env_steps),
                   static_cast<long>(p.total_steps), p.steps_per_s, p.episodes, p.mean_return, p.success_rate,
                   p.final_entropy, eta, tty ? "   " : "\n");
    });
    std::fprintf(stderr, "\ndone: %s/metrics.jsonl, %s/checkpoints/weights.pb\n", opt.run_dir.c_str(), opt.run_dir.c_str());
    return 0;
  }
  LaunchOptions opt;
  opt.config = cfg;
  opt.runs_dir = cli.Get("--runs-dir");
  opt.bin_dir = SelfDirectory();
  opt.actors = actors;
  opt.envs_per_actor = cli.Has("--envs") ? cli.GetInt("--envs")
                                         : std::max(1, static_cast<int>((cfg.ppo().n_envs() + opt.actors - 1) / opt.actors));
  opt.checkpoint_every = cli.GetInt("--checkpoint-every");
  opt.keep_checkpoints = cli.GetInt("--keep-checkpoints");
  opt.validation.every = cli.GetInt("--eval-every");
  opt.validation.episodes = cli.GetInt("--eval-episodes");
  opt.validation.sample = !cli.GetSwitch("--eval-argmax");
  opt.validation.bin_dir = opt.bin_dir;
  ValidateValidationOptions(opt.validation, opt.checkpoint_every, cfg);
  opt.actor_nice = cli.GetInt("--nice");
  opt.resume = resume;
  opt.warm_start = warm_start;
  if (!keystore.empty()) {
    MakeRunKeystore(opt.bin_dir, keystore, cfg.run_id(), opt.actors,
                    opt.runs_dir + "/" + cfg.run_id() + "/logs/qs-keys.log");
    opt.keystore = std::filesystem::absolute(keystore).string();
  }
  return RunLauncher(opt);
}

}  // namespace
}  // namespace qs

int main(int argc, char** argv) { return qs::RunMain("qs-train", qs::Main, argc, argv); }

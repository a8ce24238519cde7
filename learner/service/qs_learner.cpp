// qs-learner: the learner service of one run (learner/service/learner_service.h).
#include <filesystem>

#include "common/cli.h"
#include "common/config/text_config.h"
#include "common/logging.h"
#include "common/transport/signal_shutdown.h"
#include "common/transport/transport_flags.h"
#include "learner/service/learner_service.h"

namespace qs {
namespace {

int Main(int argc, char** argv) {
  SignalShutdown signals;  // first: every later thread inherits the blocked SIGINT/SIGTERM
  CommandLine cli("qs-learner", "Owns run NAME: publishes its config and weights, trains PPO on the chunks actors send.");
  cli.AddRunConfigFlags();
  cli.AddFlag("--run", "NAME", "run id (overrides run_id); the DDS partition");
  cli.AddFlag("--env-steps", "N", "env steps to train for (overrides ppo.total_steps)");
  cli.AddFlag("--runs-dir", "DIR", "where run folders live", "runs");
  cli.AddFlag("--checkpoint-every", "N", "save a checkpoint every N updates", "10");
  cli.AddFlag("--keep-checkpoints", "N", "checkpoints kept (the newest)", "5");
  cli.AddSwitch("--resume", "continue the run from its newest checkpoint");
  cli.AddFlag("--warm-start", "DIR", "start from a model folder's weights and progress (models/NAME), Adam afresh");
  cli.AddSwitch("--from-replay",
                "train on chunks from `qs-replay publish`: any policy version accepted, nothing recorded");
  cli.AddLogLevelFlag();
  AddTransportFlags(&cli);
  if (!cli.ParseUnlessHelp(argc, argv)) return 0;
  SetupLogging("learner", cli.Get("--log-level"));
  LearnerOptions opt;
  opt.resume = cli.GetSwitch("--resume");
  opt.warm_start = cli.Get("--warm-start");
  opt.config = opt.resume ? cli.LoadRunConfigToResume()
               : !opt.warm_start.empty() ? cli.LoadRunConfigOr(opt.warm_start + "/config.pbtxt")
                                          : cli.LoadRunConfig();
  if (cli.Has("--run")) opt.config.set_run_id(cli.Get("--run"));
  if (cli.Has("--env-steps")) opt.config.mutable_ppo()->set_total_steps(static_cast<int64_t>(cli.GetU64("--env-steps")));
  ApplyTransportFlags(cli, opt.config.mutable_transport());
  const SecurityConfig security = SecurityFromFlags(cli, "learner");
  opt.run_dir = cli.Get("--runs-dir") + "/" + opt.config.run_id();
  opt.checkpoint_every = cli.GetInt("--checkpoint-every");
  opt.keep_checkpoints = cli.GetInt("--keep-checkpoints");
  opt.from_replay = cli.GetSwitch("--from-replay");
  LearnerService service(opt, nullptr);  // validates before any DDS entity exists
  Participant participant(opt.config.transport(), "qs-learner", security);
  signals.Attach(&participant);
  LearnerService learner(opt, &participant);
  learner.Run();
  // Everything is saved and published. Nothing more is taken in, so that the teardown (the
  // service's endpoints, then the participant, as this scope ends) finds no full chunk queue
  // (Participant::StopReceiving); ExitAfter bounds it all the same.
  participant.StopReceiving();
  ExitAfter(std::chrono::seconds(5), 0);
  return 0;
}

}  // namespace
}  // namespace qs

int main(int argc, char** argv) { return qs::RunMain("qs-learner", qs::Main, argc, argv); }

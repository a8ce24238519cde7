// qs-actor: one actor process with K environments; joins a run by id (actor/service/actor_service.h).
#include <omp.h>
#include <unistd.h>

#include <cstring>

#include "actor/service/actor_service.h"
#include "common/cli.h"
#include "common/config/text_config.h"
#include "common/error.h"
#include "common/process.h"
#include "common/logging.h"
#include "common/transport/signal_shutdown.h"
#include "common/transport/transport_config.h"
#include "common/transport/transport_flags.h"

namespace qs {
namespace {

int Main(int argc, char** argv) {
  SignalShutdown signals;  // first: every later thread inherits the blocked SIGINT/SIGTERM
  CommandLine cli("qs-actor", "Joins run NAME over DDS: plays K envs with the learner's latest weights, streams chunks.");
  cli.AddFlag("--run", "NAME", "run id to join (the learner's run_id)");
  cli.AddFlag("--actor-id", "N", "this actor's id; seeds its worlds (distinct per actor)", "0");
  cli.AddFlag("--envs", "K", "environments in this process", "4");
  cli.AddFlag("--threads", "N", "threads for env stepping and the policy network (one per core given to this actor)", "1");
  cli.AddFlag("--nice", "N", "scheduling niceness, 0..19 (qs-train gives 10: see deploy/apps/train/launcher.h)", "0");
  cli.AddLogLevelFlag();
  AddTransportFlags(&cli);
  if (!cli.ParseUnlessHelp(argc, argv)) return 0;
  if (!cli.Has("--run")) throw ConfigError("--run: required (the run id to join)");
  ActorOptions opt;
  opt.run_id = cli.Get("--run");
  ValidateRunId(opt.run_id, "--run");
  opt.actor_id = static_cast<uint32_t>(cli.GetU64("--actor-id"));
  opt.envs = cli.GetInt("--envs");
  opt.threads = cli.GetInt("--threads");
  // The network's OpenMP threads follow --threads too. With OpenMP's default of one thread per
  // core, an actor's idle worker spun between the network's layers and during the whole env step:
  // 3/4 of its CPU went to spinning, taken from the learner and the other actors on the host.
  RequireRange("--threads", opt.threads, 1, 256);
  omp_set_num_threads(opt.threads);
  // Before the DDS threads exist, which inherit it (Linux's niceness is per thread).
  SetNiceness(cli.GetInt("--nice"));
  SetupLogging("actor-" + std::to_string(opt.actor_id), cli.Get("--log-level"));
  TransportConfig transport;
  ApplyTransportFlags(cli, &transport);
  const SecurityConfig security = SecurityFromFlags(cli, "actor-" + std::to_string(opt.actor_id));
  Participant participant(transport, "qs-actor-" + std::to_string(opt.actor_id), security);
  signals.Attach(&participant);
  ActorService service(opt, transport, &participant);
  service.Run();
  spdlog::info("stopped after {} chunks", service.chunks_sent());
  ExitAfter(std::chrono::seconds(5), 0);  // nothing left to send; the DDS teardown must not hang us
  return 0;
}

}  // namespace
}  // namespace qs

int main(int argc, char** argv) { return qs::RunMain("qs-actor", qs::Main, argc, argv); }

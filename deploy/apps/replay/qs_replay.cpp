// qs-replay: stored rollouts (runs/<run>/rollouts/, docs/storage.md) -> statistics, the rollout
// topic again, a recorder of a live run, or an episode video.
//
//   qs-replay stats PATH... [--json] [--episodes]
//   qs-replay publish PATH... --run NAME [--rate X] [--domain D] [--profile P]
//   qs-replay record --run NAME [--out DIR] [--domain D]
//   qs-replay render PATH... --episode A/E/N --out FILE.mp4
#include <cstdio>
#include <iostream>
#include <string>

#include "common/cli.h"
#include "common/config/run_config.h"
#include "common/config/text_config.h"
#include "common/error.h"
#include "common/logging.h"
#include "common/transport/signal_shutdown.h"
#include "common/transport/transport_config.h"
#include "common/transport/transport_flags.h"
#include "learner/replay/replay_publish.h"
#include "learner/replay/replay_record.h"
#include "deploy/apps/replay/replay_render.h"
#include "learner/replay/replay_stats.h"
#include "learner/replay/rollout_files.h"

namespace qs {
namespace {

constexpr const char* kUsage =
    "usage: qs-replay COMMAND [flags] (qs-replay COMMAND --help for each)\n"
    "  stats PATH...                      what rollout files (or folders of them) hold\n"
    "  publish PATH... --run NAME         re-stream their chunks onto qs/rollout of run NAME\n"
    "  record --run NAME                  record a live run's chunks and episodes\n"
    "  render PATH... --episode A/E/N --out FILE.mp4   one episode as a video\n";

std::vector<std::string> Paths(const CommandLine& cli, const char* command) {
  if (cli.positional().empty())
    throw ConfigError(std::string("qs-replay ") + command + ": give one or more rollout files or folders");
  return ListRolloutFiles(cli.positional());
}

std::string Require(const CommandLine& cli, const std::string& flag, const std::string& what) {
  if (!cli.Has(flag)) throw ConfigError(flag + ": required (" + what + ")");
  return cli.Get(flag);
}

int Stats(int argc, char** argv) {
  CommandLine cli("qs-replay stats", "Counts what rollout files hold: chunks, steps, episodes, versions, damage.");
  cli.AddSwitch("--json", "one JSON object instead of text");
  cli.AddSwitch("--list-episodes", "also list every episode (the A/E/N ids render takes)");
  cli.AddLogLevelFlag();
  cli.AddUsageNote("positional: PATH... rollout files or folders of them\n");
  if (!cli.ParseUnlessHelp(argc, argv)) return 0;
  SetupLogging("qs-replay", cli.Get("--log-level"));
  const RolloutStats st = ComputeRolloutStats(Paths(cli, "stats"));
  const bool episodes = cli.GetSwitch("--list-episodes");
  std::cout << (cli.GetSwitch("--json") ? RolloutStatsJson(st, episodes) : RolloutStatsText(st, episodes));
  return 0;
}

// --config / --set give the transport settings as for the services; the flags override them.
TransportConfig Transport(const CommandLine& cli) {
  RunConfig cfg = cli.LoadRunConfig();
  ApplyTransportFlags(cli, cfg.mutable_transport());
  ValidateRunConfig(cfg);
  return cfg.transport();
}

int Publish(int argc, char** argv) {
  SignalShutdown signals;  // first: later threads inherit the blocked signals
  CommandLine cli("qs-replay publish", "Re-streams stored chunks onto qs/rollout, in file order, for qs-learner --from-replay.");
  cli.AddRunConfigFlags();
  cli.AddFlag("--run", "NAME", "run to publish into (DDS partition; each chunk's run_id is set to it)");
  cli.AddFlag("--rate", "X", "chunks per second (0: as fast as the reader takes them)", "0");
  cli.AddFlag("--wait", "S", "seconds to wait for a reader", "60");
  cli.AddLogLevelFlag();
  AddTransportFlags(&cli);
  cli.AddUsageNote("positional: PATH... rollout files or folders of them\n");
  if (!cli.ParseUnlessHelp(argc, argv)) return 0;
  SetupLogging("replay", cli.Get("--log-level"));
  PublishOptions opt;
  opt.run = Require(cli, "--run", "the run id of the learner to feed");
  ValidateRunId(opt.run, "--run");
  opt.rate = cli.GetDouble("--rate");
  RequireRange("--rate", opt.rate, 0.0, 1e6);
  opt.wait_s = cli.GetDouble("--wait");
  RequireRange("--wait", opt.wait_s, 0.0, 1e6);
  opt.files = Paths(cli, "publish");
  opt.transport = Transport(cli);
  const SecurityConfig security = SecurityFromFlags(cli, "replay");
  Participant participant(opt.transport, "qs-replay", security);
  signals.Attach(&participant);
  const PublishResult r = PublishRollouts(opt, &participant);
  std::printf("published %llu chunks (%llu steps) from %zu files to run '%s'%s%s; %llu corrupt records skipped\n",
              static_cast<unsigned long long>(r.chunks), static_cast<unsigned long long>(r.steps), opt.files.size(),
              opt.run.c_str(), r.reader_left ? "; the reader left before the end" : "",
              r.interrupted ? "; interrupted" : "", static_cast<unsigned long long>(r.corrupt_records));
  std::fflush(stdout);
  ExitAfter(std::chrono::seconds(5), 0);  // done; the DDS teardown must not hang us
  return 0;
}

int Record(int argc, char** argv) {
  SignalShutdown signals;
  CommandLine cli("qs-replay record", "Records a live run's chunks and episode summaries until SIGINT / SIGTERM.");
  cli.AddRunConfigFlags();
  cli.AddFlag("--run", "NAME", "run to record");
  cli.AddFlag("--runs-dir", "DIR", "where run folders live", "runs");
  cli.AddFlag("--out", "DIR", "folder for the files (default: RUNS_DIR/NAME/recorded)");
  cli.AddFlag("--rotate-mb", "N", "finish a file at N MiB (default: the run's storage.rotate_mb)");
  cli.AddFlag("--wait", "S", "give up if the run's config has not arrived after S seconds (0: wait)", "0");
  cli.AddLogLevelFlag();
  AddTransportFlags(&cli);
  if (!cli.ParseUnlessHelp(argc, argv)) return 0;
  SetupLogging("recorder", cli.Get("--log-level"));
  RecordOptions opt;
  opt.run = Require(cli, "--run", "the run id to record");
  ValidateRunId(opt.run, "--run");
  opt.out_dir = cli.Has("--out") ? cli.Get("--out") : cli.Get("--runs-dir") + "/" + opt.run + "/recorded";
  if (cli.Has("--rotate-mb")) {
    opt.rotate_mb = cli.GetInt("--rotate-mb");
    RequireRange("--rotate-mb", opt.rotate_mb, 1, 65536);
  }
  opt.wait_s = cli.GetDouble("--wait");
  RequireRange("--wait", opt.wait_s, 0.0, 1e6);
  opt.transport = Transport(cli);
  const SecurityConfig security = SecurityFromFlags(cli, "recorder");
  Participant participant(opt.transport, "qs-replay-record", security);
  signals.Attach(&participant);
  const RecordResult r = RecordRollouts(opt, &participant);
  const RecordingStatus& s = r.status;
  if (r.got_config) {
    std::printf("recorded %llu chunks, %llu episodes, %llu bytes in %u finished files under %s; %llu chunks rejected\n",
                static_cast<unsigned long long>(s.chunks()), static_cast<unsigned long long>(s.episodes()),
                static_cast<unsigned long long>(s.bytes()), s.files_finished(), opt.out_dir.c_str(),
                static_cast<unsigned long long>(r.rejected));
    std::fflush(stdout);
  }
  if (!s.error().empty()) throw IoError("recording stopped: " + s.error());
  ExitAfter(std::chrono::seconds(5), 0);
  return 0;
}

int Render(int argc, char** argv) {
  CommandLine cli("qs-replay render", "Writes one stored episode as an MP4: depth, both entropy maps, top-down track.");
  cli.AddFlag("--episode", "A/E/N", "actor id / env id / episode id (qs-replay stats --episodes lists them)");
  cli.AddFlag("--out", "FILE.mp4", "the video to write");
  cli.AddFlag("--fps", "F", "frames per second", "10");
  cli.AddLogLevelFlag();
  cli.AddUsageNote("positional: PATH... rollout files or folders of them\n");
  if (!cli.ParseUnlessHelp(argc, argv)) return 0;
  SetupLogging("qs-replay", cli.Get("--log-level"));
  RenderOptions opt;
  opt.episode = ParseEpisodeRef(Require(cli, "--episode", "which episode, as A/E/N"));
  opt.out = Require(cli, "--out", "the .mp4 to write");
  opt.fps = cli.GetDouble("--fps");
  RequireRange("--fps", opt.fps, 1.0, 240.0);
  opt.files = Paths(cli, "render");
  const RenderResult r = RenderEpisode(opt);
  std::printf("wrote %s: %d frames (steps %d .. %d)%s\n", opt.out.c_str(), r.frames, r.first_step, r.last_step,
              r.has_summary ? "" : "; no EpisodeSummary stored, so no world or track");
  return 0;
}

int Main(int argc, char** argv) {
  const std::string command = argc >= 2 ? argv[1] : "";
  if (command == "--help" || command == "-h") {
    std::cout << kUsage;
    return 0;
  }
  if (command.empty()) throw ConfigError("give a command: stats, publish, record or render (see qs-replay --help)");
  // The subcommand's argv starts at its name, which CommandLine::Parse skips like a program name.
  if (command == "stats") return Stats(argc - 1, argv + 1);
  if (command == "publish") return Publish(argc - 1, argv + 1);
  if (command == "record") return Record(argc - 1, argv + 1);
  if (command == "render") return Render(argc - 1, argv + 1);
  throw ConfigError("'" + command + "': unknown command (stats, publish, record or render; see qs-replay --help)");
}

}  // namespace
}  // namespace qs

int main(int argc, char** argv) { return qs::RunMain("qs-replay", qs::Main, argc, argv); }

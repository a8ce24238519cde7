// qs-monitor: watches a run's metrics, episodes and heartbeats over DDS, like any subscriber.
//
//   qs-monitor --run NAME            live view, refreshed every second
//   qs-monitor --run NAME --json     one JSON object per message: {"topic", "source", "message"}
//   qs-monitor --run NAME --once     waits for one TrainingMetrics message, prints it as JSON, exits
//                                    (exit 1 if none arrives within --timeout seconds)
#include <google/protobuf/util/json_util.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <string>

#include "common/cli.h"
#include "common/error.h"
#include "common/logging.h"
#include "common/transport/participant.h"
#include "common/transport/reader.h"
#include "common/transport/signal_shutdown.h"
#include "common/transport/transport_config.h"
#include "common/transport/transport_flags.h"
#include "proto/episode.pb.h"
#include "proto/metrics.pb.h"
#include "proto/status.pb.h"

namespace qs {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

std::string Json(const google::protobuf::Message& m) {
  std::string out;
  google::protobuf::util::JsonPrintOptions opt;
  opt.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(m, &out, opt);
  return out;
}

void PrintJson(const char* topic, const std::string& source, const google::protobuf::Message& m) {
  std::printf("{\"topic\": \"%s\", \"source\": \"%s\", \"message\": %s}\n", topic, source.c_str(), Json(m).c_str());
  std::fflush(stdout);
}

const char* StateName(ProcessState s) {
  switch (s) {
    case STATE_STARTING: return "starting";
    case STATE_WAITING: return "waiting";
    case STATE_RUNNING: return "running";
    case STATE_CHECKPOINTING: return "checkpointing";
    case STATE_STOPPING: return "stopping";
    default: return "unknown";
  }
}

int Main(int argc, char** argv) {
  SignalShutdown signals;
  CommandLine cli("qs-monitor", "Shows a run's training metrics, episodes and processes (DDS topics qs/metrics, qs/episode, qs/status).");
  cli.AddFlag("--run", "NAME", "run id to watch");
  cli.AddSwitch("--json", "one JSON object per message instead of the live view");
  cli.AddSwitch("--once", "wait for one metrics message, print it as JSON and exit");
  cli.AddFlag("--timeout", "S", "with --once: give up after S seconds (exit 1)", "60");
  cli.AddLogLevelFlag("warn");
  AddTransportFlags(&cli);
  if (!cli.ParseUnlessHelp(argc, argv)) return 0;
  if (!cli.Has("--run")) throw ConfigError("--run: required (the run id to watch)");
  const std::string run = cli.Get("--run");
  ValidateRunId(run, "--run");
  SetupLogging("qs-monitor", cli.Get("--log-level"));
  TransportConfig tc;
  ApplyTransportFlags(cli, &tc);
  Participant participant(tc, "qs-monitor", SecurityFromFlags(cli, "monitor"));
  signals.Attach(&participant);
  Reader<TrainingMetrics> metrics(participant, kMetricsTopic, run, tc);
  Reader<EpisodeSummary> episodes(participant, kEpisodeTopic, run, tc);
  Reader<Heartbeat> status(participant, kStatusTopic, run, tc);

  const bool once = cli.GetSwitch("--once"), json = cli.GetSwitch("--json");
  const auto deadline = Clock::now() + std::chrono::duration<double>(cli.GetDouble("--timeout"));
  std::vector<Received<TrainingMetrics>> m;
  std::vector<Received<EpisodeSummary>> e;
  std::vector<Received<Heartbeat>> h;
  TrainingMetrics last_metrics;
  LearnerStatus learner;
  std::map<uint32_t, std::pair<ActorStatus, Clock::time_point>> actors;
  uint64_t episodes_seen = 0;
  auto last_draw = Clock::now() - 1h;
  while (!participant.shutdown_requested()) {
    m.clear();
    e.clear();
    h.clear();
    (void)metrics.Take(&m, 200ms);  // a wait of at most 200 ms; shutdown is the loop's own condition
    episodes.TakeAvailable(&e, 256);
    status.TakeAvailable(&h, 256);
    if (once) {
      if (!m.empty()) {
        PrintJson("qs/metrics", m.front().source, m.front().message);
        return 0;
      }
      if (Clock::now() > deadline) {
        std::fprintf(stderr, "qs-monitor: no metrics from run '%s' within %s s\n", run.c_str(), cli.Get("--timeout").c_str());
        return 1;
      }
      continue;
    }
    if (json) {
      for (const auto& r : m) PrintJson("qs/metrics", r.source, r.message);
      for (const auto& r : e) PrintJson("qs/episode", r.source, r.message);
      for (const auto& r : h) PrintJson("qs/status", r.source, r.message);
      continue;
    }
    for (const auto& r : m) last_metrics = r.message;
    episodes_seen += e.size();
    for (const auto& r : h) {
      if (r.message.has_learner()) learner = r.message.learner();
      if (r.message.has_actor()) actors[r.message.actor().actor_id()] = {r.message.actor(), Clock::now()};
    }
    if (Clock::now() - last_draw < 1s) continue;
    last_draw = Clock::now();
    const auto& x = last_metrics;
    if (isatty(STDOUT_FILENO)) std::printf("\033[H\033[2J");
    std::printf("run %s   learner %s on %s (pid %ld): policy v%lu, update %lu, %ld env steps, %.0f steps/s\n", run.c_str(),
                StateName(learner.state()), learner.host().c_str(), static_cast<long>(learner.pid()),
                static_cast<unsigned long>(learner.policy_version()), static_cast<unsigned long>(learner.update()),
                static_cast<long>(learner.env_steps()), learner.env_steps_per_s());
    std::printf("losses   policy %.4f  value %.4f  entropy %.3f  KL %.5f  clip %.3f  EV %.3f  lr %.2e  |g| %.3f  %.0f samples/s\n",
                x.policy_loss(), x.value_loss(), x.entropy(), x.approx_kl(), x.clip_fraction(), x.explained_variance(),
                x.learning_rate(), x.grad_norm(), x.samples_per_s());
    std::printf("episodes %u in the last update: return %.2f  success %.2f  final H_mu %.3f  invalid %.1f   (%lu summaries seen)\n",
                x.episodes().episodes(), x.episodes().mean_return(), x.episodes().success_rate(),
                x.episodes().mean_final_entropy(), x.episodes().mean_invalid_actions(),
                static_cast<unsigned long>(episodes_seen));
    std::printf("dropped  stale %lu  bad shape %lu  non-finite %lu  bad value %lu  wrong run %lu  unparsable %lu  lost %lu  "
                "payload corrupt/size/claim %lu/%lu/%lu   lag %.2f (max %u)\n",
                static_cast<unsigned long>(x.dropped().stale()), static_cast<unsigned long>(x.dropped().bad_shape()),
                static_cast<unsigned long>(x.dropped().non_finite()), static_cast<unsigned long>(x.dropped().bad_value()),
                static_cast<unsigned long>(x.dropped().wrong_run()), static_cast<unsigned long>(x.dropped().unparsable()),
                static_cast<unsigned long>(x.dropped().lost()), static_cast<unsigned long>(x.dropped().corrupt_payload()),
                static_cast<unsigned long>(x.dropped().payload_size()), static_cast<unsigned long>(x.dropped().payload_claim()),
                x.mean_policy_lag(), x.max_policy_lag());
    std::printf("actors   %-6s %-20s %-8s %-5s %-10s %-8s %s\n", "id", "host", "pid", "envs", "steps/s", "version", "last heartbeat");
    for (const auto& [id, a] : actors) {
      std::printf("         %-6u %-20s %-8ld %-5u %-10.0f v%-7lu %.1f s ago (%s)\n", id, a.first.host().c_str(),
                  static_cast<long>(a.first.pid()), a.first.envs(), a.first.steps_per_s(),
                  static_cast<unsigned long>(a.first.policy_version()),
                  std::chrono::duration<double>(Clock::now() - a.second).count(), StateName(a.first.state()));
    }
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace
}  // namespace qs

int main(int argc, char** argv) { return qs::RunMain("qs-monitor", qs::Main, argc, argv); }

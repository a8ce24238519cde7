// qs-bench train: end-to-end training speed (env steps per second consumed by the learner) of
// qs-train with a learner and N actors on this machine, beside each component's own rate.
//
//   qs-bench train [--config F] [--set k=v]... [--actors N] [--envs K] [--updates U] [--reps R]
//
// Components, measured first in this process, each the median of --reps repetitions:
//   env_steps_per_s_1core:     BatchedEnv::Step of K envs on one thread, random valid actions;
//   act_steps_per_s_1thread:   PolicyNet::Act on K envs (sampling), one OpenMP thread;
//   actor_steps_per_s_1core:   RolloutCollector::Collect of K envs x seq_len steps on one thread:
//                              what one qs-actor process does per core, less the DDS writes;
//   learner_update_seconds:    one PpoUpdater::Update over the run's batch (n_envs x n_steps,
//                              n_epochs) with all OpenMP threads, on random well-formed data;
//   alternating_env_steps_per_s: the rate if collection and update took turns, each with every
//                              core (one actor per core, then the update on all threads), as a
//                              synchronous PPO does: 1 / (update s / batch + 1 / (cores x actor
//                              rate)). qs-train overlaps them (chunks one policy version old are
//                              accepted), so it should beat this.
// End to end: `qs-train --actors N --envs K --env-steps (U + 1) x batch` as a child process (the
// binaries beside this one), on a run folder in /tmp that is removed afterwards; the figure is
// the median of the learner's per-update env_steps_per_s over updates 2 .. U + 1 (update 1
// includes start-up), printed with the alternating rate as its baseline.
//   --nice N is passed to qs-train (its default 10 otherwise), to compare schedules.
//   --secure also runs qs-train --secure (a keystore per run, every process its own identity,
//   chunks and weights encrypted) --e2e-reps times, alternating with as many plain runs, and
//   prints end_to_end_env_steps_per_s_secured with the median of the per-pair ratios to plain.
//   --link-rate RATE (needs root) also runs the same training across network-namespace hosts
//   (tests/integration/netns.h) --e2e-reps times, alternating with the plain runs: qs-learner on
//   a host of its own, one qs-actor on each other host, each actor host's link shaped to RATE
//   both ways (tc tbf, e.g. 1gbit), the multihost profile as docs/multihost.md runs it; it prints
//   end_to_end_env_steps_per_s_hosts with the median of the per-pair ratios to loopback.
//   --bf16 also runs qs-train with --set network.precision=bf16 (learner and actors) --e2e-reps
//   times, alternating with the plain runs (fp32 unless the config says otherwise), and prints
//   end_to_end_env_steps_per_s_bf16 with the median of the per-pair ratios to plain.
#include <omp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "actor/env/batched_env.h"
#include "actor/service/rollout_collector.h"
#include "common/config/run_config.h"
#include "common/config/scenario.h"
#include "common/cli.h"
#include "common/config/text_config.h"
#include "common/error.h"
#include "common/host.h"
#include "common/nn/network_config.h"
#include "common/nn/policy_net.h"
#include "common/process.h"
#include "common/random.h"
#include "deploy/apps/bench/bench_cli.h"
#include "deploy/apps/bench/benches.h"
#include "deploy/apps/bench/random_batch.h"
#include "deploy/apps/bench/report.h"
#include "learner/ppo/ppo_config.h"
#include "learner/ppo/ppo_updater.h"
#include "learner/service/metrics_log.h"
#include "deploy/apps/bench/netns_lan.h"  // the namespace LAN of the multi-host tests, for --link-rate

namespace qs::bench {
namespace {

// Runs argv with stdout and stderr to log_path and waits; returns the exit status.
int RunChild(const std::vector<std::string>& argv, const std::string& log_path) {
  const pid_t pid = SpawnLogged(argv, log_path);
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

}  // namespace

int RunTrainBench(const std::vector<std::string>& args) {
  CommandLine cli("qs-bench train", "End-to-end env steps/s of qs-train (learner + N actors), beside each component's rate.");
  cli.AddRunConfigFlags();
  cli.AddFlag("--actors", "N", "actor processes", "2");
  cli.AddFlag("--envs", "K", "envs per actor", "8");
  cli.AddFlag("--updates", "U", "timed updates (one more is run first and not counted)", "4");
  cli.AddFlag("--reps", "R", "repetitions of each component measurement", "3");
  cli.AddFlag("--nice", "N", "the actors' niceness, passed to qs-train (unless given: qs-train's own)");
  cli.AddSwitch("--no-end-to-end", "only the component rates");
  cli.AddSwitch("--secure", "also end to end with qs-train --secure (DDS Security), alternating with the plain run");
  cli.AddSwitch("--bf16", "also end to end with network.precision=bf16, alternating with the plain run");
  cli.AddFlag("--e2e-reps", "N", "with --secure, --bf16 or --link-rate: end-to-end runs of each kind", "3");
  cli.AddFlag("--link-rate", "RATE",
              "also end to end across namespace hosts, each actor host's link shaped to RATE (e.g. 1gbit; root)");
  if (!ParseSubcommand(&cli, args)) return 0;
  const int actors = cli.GetInt("--actors"), envs = cli.GetInt("--envs"), updates = cli.GetInt("--updates"),
            reps = cli.GetInt("--reps");
  RequireRange("--actors", actors, 1, 64);
  RequireRange("--envs", envs, 1, 256);
  RequireRange("--updates", updates, 1, 1000);
  RequireRange("--reps", reps, 1, 100);
  const RunConfig cfg = cli.LoadRunConfig();
  ValidateRunConfig(cfg);
  const PpoConfig& ppo = cfg.ppo();
  const int64_t batch_steps = static_cast<int64_t>(ppo.n_envs()) * ppo.n_steps();
  const int cores = omp_get_num_procs(), threads = omp_get_max_threads();
  const std::string nice = cli.Has("--nice") ? cli.Get("--nice") : "qs-train's default";
  const std::string extra = "\"actors\": " + std::to_string(actors) + ", \"envs_per_actor\": " + std::to_string(envs) +
                            ", \"cores\": " + std::to_string(cores) + ", \"epochs\": " + std::to_string(ppo.n_epochs()) +
                            ", \"batch_steps\": " + std::to_string(batch_steps) +
                            ", \"actor_nice\": \"" + nice + "\"";
  const ScenarioConfig scenario = ResolveScenario(cfg.scenario());
  const nn::PolicyNetConfig net_cfg = nn::FromProto(cfg.network());
  Rng rng(7);

  // 1. The actor's work on one core: env steps, Act, and both together as qs-actor runs them.
  omp_set_num_threads(1);
  nn::PolicyNet act_net(net_cfg);
  std::vector<double> env_rate, act_rate, actor_rate;
  {
    BatchedEnv benv(scenario, cfg.env(), envs, cfg.seeds().train_base(), 0, net_cfg.inputs);
    benv.Reset();
    std::vector<int> actions(envs);
    const int steps = 128;
    for (int r = 0; r < reps; ++r) {
      const double t0 = NowSeconds();
      for (int t = 0; t < steps; ++t) {
        for (int e = 0; e < envs; ++e) actions[e] = static_cast<int>(rng.Below(net_cfg.n_actions));
        benv.Step(actions);
      }
      env_rate.push_back(steps * envs / (NowSeconds() - t0));
    }
  }
  {
    const int64_t S = net_cfg.image_size, V = net_cfg.action_vector_size, H = net_cfg.state_size();
    std::vector<uint8_t> obs(envs * net_cfg.inputs.channels() * S * S), starts(envs, 0);
    for (auto& v : obs) v = static_cast<uint8_t>(rng.NextU64());
    std::vector<float> av(envs * V, 0.5f), h(envs * H, 0.0f), c(envs * H, 0.0f), logp(envs), value(envs);
    std::vector<int32_t> action(envs);
    const int calls = 64;
    for (int r = 0; r <= reps; ++r) {  // the first repetition warms up the workspaces
      const double t0 = NowSeconds();
      for (int i = 0; i < calls; ++i)
        act_net.Act({nn::PackedObs(obs.data(), av.data(), S, net_cfg.inputs), starts.data(), h.data(), c.data(), envs},
                    {h.data(), c.data(), action.data(), logp.data(), value.data(), nullptr}, nn::ActMode::kSample, &rng);
      if (r > 0) act_rate.push_back(calls * envs / (NowSeconds() - t0));
    }
  }
  {
    BatchedEnv benv(scenario, cfg.env(), envs, cfg.seeds().train_base(), 0, net_cfg.inputs);
    RolloutCollector collector(&benv, &act_net, 11);
    RolloutBatch batch;
    batch.Allocate(envs, ppo.seq_len(), ppo.seq_len(), net_cfg.image_size, net_cfg.action_vector_size,
                   net_cfg.state_size(), net_cfg.inputs.channels());
    std::vector<FinishedEpisode> finished;
    for (int r = 0; r < reps; ++r) {
      const double t0 = NowSeconds();
      collector.Collect(&batch, &finished);
      actor_rate.push_back(envs * ppo.seq_len() / (NowSeconds() - t0));
    }
  }
  omp_set_num_threads(threads);
  const double actor_1core = Median(actor_rate);
  Print({"train", "env_steps_per_s_1core", "steps/s", Median(env_rate), "", 0, reps, extra});
  Print({"train", "act_steps_per_s_1thread", "steps/s", Median(act_rate), "", 0, reps, extra});
  Print({"train", "actor_steps_per_s_1core", "steps/s", actor_1core, "", 0, reps, extra});

  // 2. The learner's update over the run's batch, all threads.
  std::vector<double> update_s;
  {
    nn::PolicyNet net(net_cfg);
    PpoUpdater updater(ppo, &net);
    RolloutBatch batch;
    batch.Allocate(ppo.n_envs(), ppo.n_steps(), ppo.seq_len(), net_cfg.image_size, net_cfg.action_vector_size,
                   net_cfg.state_size(), net_cfg.inputs.channels());
    FillRandomBatch(&batch, rng);
    for (int r = 0; r < reps; ++r) {
      const UpdateStats s = updater.Update(batch);
      if (s.skipped) throw std::runtime_error("benchmark update skipped: " + s.skip_reason);
      update_s.push_back(s.seconds);
    }
  }
  const double update_seconds = Median(update_s);
  Print({"train", "learner_update_seconds", "s", update_seconds, "", 0, reps,
         extra + ", \"threads\": " + std::to_string(threads)});
  Print({"train", "learner_env_steps_per_s", "steps/s", batch_steps / update_seconds, "", 0, reps,
         extra + ", \"threads\": " + std::to_string(threads)});
  const double alternating = 1.0 / (update_seconds / batch_steps + 1.0 / (std::min(cores, actors) * actor_1core));
  Print({"train", "alternating_env_steps_per_s", "steps/s", alternating, "", 0, 0, extra});
  if (cli.GetSwitch("--no-end-to-end")) return 0;

  // 3. End to end: qs-train as a user runs it; with --secure, also with DDS Security, alternating.
  struct EndToEnd {
    double median = 0, mean_over_updates = 0, mean_lag = 0;
    size_t updates = 0;
  };
  const std::string bin_dir = SelfDirectory();
  std::unique_ptr<NetnsLan> lan;
  if (cli.Has("--link-rate")) {
    std::string why;
    lan = NetnsLan::Create(NetnsPrefix("train"), actors + 1, &why);
    if (!lan) throw ConfigError("--link-rate: " + why);
    for (int host = 0; host < actors; ++host)
      if (!lan->ShapeLink(host, cli.Get("--link-rate"), &why)) throw ConfigError("--link-rate: " + why);
  }
  // The run across the namespace hosts: what qs-train does, by hand, one process per host.
  auto across_hosts = [&](const std::string& dir) {
    RunConfig run = cfg;
    run.set_run_id("bench-train");
    run.mutable_ppo()->set_total_steps((updates + 1) * batch_steps);
    const std::string config_path = dir + "/launch.pbtxt";
    { std::ofstream(config_path) << ToTextConfig(run); }
    const int learner_host = actors;  // its link unshaped: the learner's host has the fast uplink
    const std::vector<std::string> env = {"QS_DDS_INTERFACE=eth0", "QS_DDS_LEARNER_HOST=" + lan->address(learner_host)};
    const pid_t learner = SpawnLogged(
        lan->Command(learner_host, env,
                     {bin_dir + "/qs-learner", "--config", config_path, "--runs-dir", dir, "--checkpoint-every",
                      "1000", "--profile", "multihost", "--peers", lan->peers_of(learner_host)}),
        dir + "/learner.log");
    std::vector<pid_t> actor_pids;
    for (int id = 0; id < actors; ++id) {
      actor_pids.push_back(SpawnLogged(
          lan->Command(id, env,
                       {bin_dir + "/qs-actor", "--run", "bench-train", "--actor-id", std::to_string(id), "--envs",
                        std::to_string(envs), "--profile", "multihost", "--peers", lan->peers_of(id), "--nice",
                        cli.Has("--nice") ? cli.Get("--nice") : "10"}),
          dir + "/actor-" + std::to_string(id) + ".log"));
    }
    int status = 0;
    waitpid(learner, &status, 0);  // it exits at total_steps, as under qs-train
    for (pid_t a : actor_pids) kill(a, SIGTERM);
    for (pid_t a : actor_pids) waitpid(a, nullptr, 0);
    return status;
  };
  enum class Kind { kPlain, kSecure, kHosts, kBf16 };
  auto end_to_end = [&](Kind kind, int rep) {
    char tmpl[] = "/tmp/qs-bench-train-XXXXXX";
    if (!mkdtemp(tmpl)) throw IoError("cannot create a folder in /tmp");
    const std::string dir = tmpl;
    const bool secure = kind == Kind::kSecure;
    std::vector<std::string> child{bin_dir + "/qs-train", "--runs-dir", dir, "--run", "bench-train",
                                   "--actors", std::to_string(actors), "--envs", std::to_string(envs),
                                   "--env-steps", std::to_string((updates + 1) * batch_steps), "--checkpoint-every", "1000"};
    if (cli.Has("--config")) child.insert(child.end(), {"--config", cli.Get("--config")});
    for (const auto& s : cli.GetAll("--set")) child.insert(child.end(), {"--set", s});
    if (cli.Has("--nice")) child.insert(child.end(), {"--nice", cli.Get("--nice")});
    if (secure) child.push_back("--secure");  // its keystore in the run folder, made by qs-keys
    if (kind == Kind::kBf16) child.insert(child.end(), {"--set", "network.precision=bf16"});
    // A domain of its own, so that other runs on this host are not disturbed (and do not disturb).
    child.insert(child.end(), {"--domain", std::to_string(100 + (getpid() + rep) % 100)});
    const int status = kind == Kind::kHosts ? across_hosts(dir) : RunChild(child, dir + "/qs-train.log");
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      throw std::runtime_error(std::string(kind == Kind::kHosts ? "qs-learner" : "qs-train") + " failed (status " +
                               std::to_string(status) + "); see " + dir);
    }
    std::vector<double> rates;
    double first_steps = 0, first_wall = 0, last_steps = 0, last_wall = 0, lag = 0;
    for (const TrainingMetrics& m : ReadMetricsFile(dir + "/bench-train/metrics.jsonl")) {
      if (m.update() == 1) {
        first_steps = static_cast<double>(m.env_steps());
        first_wall = m.wall_time_s();
        continue;
      }
      rates.push_back(m.env_steps_per_s());
      lag += m.mean_policy_lag();
      last_steps = static_cast<double>(m.env_steps());
      last_wall = m.wall_time_s();
    }
    if (rates.size() < static_cast<size_t>(updates)) {
      throw std::runtime_error("qs-train wrote " + std::to_string(rates.size() + 1) + " updates, expected " +
                               std::to_string(updates + 1) + "; see " + dir);
    }
    std::filesystem::remove_all(dir);
    const char* kind_name = kind == Kind::kSecure ? " secured"
                            : kind == Kind::kHosts ? " across hosts"
                            : kind == Kind::kBf16  ? " bf16"
                                                   : "";
    std::fprintf(stderr, "end to end%s, rep %d: %.1f env steps/s\n", kind_name, rep, Median(rates));
    return EndToEnd{Median(rates), (last_steps - first_steps) / (last_wall - first_wall), lag / rates.size(),
                    rates.size()};
  };
  const bool secure = cli.GetSwitch("--secure"), bf16 = cli.GetSwitch("--bf16");
  if (bf16 && nn::RunnablePrecision(nn::Precision::kBf16) != nn::Precision::kBf16)
    throw ConfigError("--bf16: this CPU has no AVX512_BF16");
  const int e2e_reps = secure || lan || bf16 ? cli.GetInt("--e2e-reps") : 1;
  RequireRange("--e2e-reps", e2e_reps, 1, 100);
  std::vector<EndToEnd> plain, secured, hosts, bf16_runs;
  for (int r = 0; r < e2e_reps; ++r) {
    // Alternate the order, so that load from other processes falls on all alike.
    if (r % 2 == 1) {
      if (bf16) bf16_runs.push_back(end_to_end(Kind::kBf16, r));
      if (lan) hosts.push_back(end_to_end(Kind::kHosts, r));
      if (secure) secured.push_back(end_to_end(Kind::kSecure, r));
    }
    plain.push_back(end_to_end(Kind::kPlain, r));
    if (r % 2 == 0) {
      if (secure) secured.push_back(end_to_end(Kind::kSecure, r));
      if (lan) hosts.push_back(end_to_end(Kind::kHosts, r));
      if (bf16) bf16_runs.push_back(end_to_end(Kind::kBf16, r));
    }
  }
  auto median_of = [](const std::vector<EndToEnd>& v, double EndToEnd::*field) {
    std::vector<double> x;
    for (const EndToEnd& e : v) x.push_back(e.*field);
    return Median(x);
  };
  auto details = [&](const std::vector<EndToEnd>& v) {
    return extra + ", \"mean_over_updates\": " + std::to_string(median_of(v, &EndToEnd::mean_over_updates)) +
           ", \"mean_policy_lag\": " + std::to_string(median_of(v, &EndToEnd::mean_lag));
  };
  const double e2e = median_of(plain, &EndToEnd::median);
  Print({"train", "end_to_end_env_steps_per_s", "steps/s", e2e, "alternating_env_steps_per_s", e2e / alternating,
         e2e_reps == 1 ? static_cast<int>(plain.front().updates) : e2e_reps, details(plain)});
  if (secure) {
    // The ratio is the median of each repetition's secured / plain pair, run one after the other.
    std::vector<double> ratios;
    for (int r = 0; r < e2e_reps; ++r) ratios.push_back(secured[r].median / plain[r].median);
    Print({"train", "end_to_end_env_steps_per_s_secured", "steps/s", median_of(secured, &EndToEnd::median),
           "end_to_end_env_steps_per_s", Median(ratios), e2e_reps, details(secured)});
  }
  if (bf16) {
    std::vector<double> ratios;
    for (int r = 0; r < e2e_reps; ++r) ratios.push_back(bf16_runs[r].median / plain[r].median);
    Print({"train", "end_to_end_env_steps_per_s_bf16", "steps/s", median_of(bf16_runs, &EndToEnd::median),
           "end_to_end_env_steps_per_s", Median(ratios), e2e_reps, details(bf16_runs)});
  }
  if (lan) {
    std::vector<double> ratios;
    for (int r = 0; r < e2e_reps; ++r) ratios.push_back(hosts[r].median / plain[r].median);
    Print({"train", "end_to_end_env_steps_per_s_hosts", "steps/s", median_of(hosts, &EndToEnd::median),
           "end_to_end_env_steps_per_s", Median(ratios), e2e_reps,
           details(hosts) + ", \"link_rate\": \"" + Escape(cli.Get("--link-rate")) + "\""});
  }
  return 0;
}

}  // namespace qs::bench

// qs-bench nn: the thesis policy network and a PPO update, beside PyTorch in the same run.
//
//   qs-bench nn [--reps N] [--act-calls N] [--no-torch] [--no-memory]
//               [--python PATH] [--torch-script PATH]
//
// train_samples_per_s:   Evaluate + PPO loss + Backward + grad-norm clip + Adam on one minibatch
//                        of 16 sequences x 64 steps (1024 samples), median of --reps.
// act_steps_per_s_b1/16: PolicyNet::Act (features, LSTM step, heads, sampling) for 1 and 16 envs,
//                        env steps per second, median of --reps runs of --act-calls calls.
// Each has "baseline": the same measurement by tests/reference/bench_torch.py (PyTorch, same
// shapes, same thread count), run by this process before its own measurements, and the ratio.
// update_peak_rss:       peak resident memory of the process through one PpoUpdater::Update over
//                        an 8,192-step batch (16 envs x 512 steps, 2 epochs of 1024-sample
//                        minibatches), measured first, so that nothing else has raised the peak;
//                        with update_seconds and update_samples_per_s of that update.
#include <omp.h>
#include <sys/resource.h>

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/config.h"
#include "common/nn/policy_net.h"
#include "common/random.h"
#include "deploy/bench/benches.h"
#include "deploy/bench/report.h"
#include "learner/optim/adam.h"
#include "learner/optim/grad_clip.h"
#include "learner/ppo/ppo_loss.h"
#include "learner/ppo/ppo_updater.h"

namespace qs::bench {
namespace {

double PeakRssMb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;  // kilobytes on Linux
}

// Runs the PyTorch baseline; "metric value" lines into a map (empty if it could not run).
std::map<std::string, double> RunTorch(const std::string& python, const std::string& script, int reps,
                                       int act_calls, int threads) {
  std::map<std::string, double> out;
  const std::string cmd = python + " " + script + " --threads " + std::to_string(threads) + " --reps " +
                          std::to_string(reps) + " --act-calls " + std::to_string(act_calls) + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char line[512];
  while (std::fgets(line, sizeof line, p)) {
    char name[128];
    double v;
    if (std::sscanf(line, "%127s %lf", name, &v) == 2) out[name] = v;
    else std::fprintf(stderr, "bench_torch.py: %s", line);
  }
  if (pclose(p) != 0) std::fprintf(stderr, "qs-bench nn: '%s' failed; no PyTorch baseline\n", cmd.c_str());
  return out;
}

void FillRandomBatch(RolloutBatch* b, Rng& rng) {
  for (auto& v : b->obs) v = static_cast<uint8_t>(rng.NextU64());
  for (auto& v : b->action_vec) v = static_cast<float>(rng.Uniform());
  for (auto& v : b->actions) v = static_cast<int32_t>(rng.Below(6));
  for (auto& v : b->logp) v = -1.79f;
  for (auto& v : b->values) v = static_cast<float>(rng.Uniform(-1, 1));
  for (auto& v : b->rewards) v = static_cast<float>(rng.Uniform(-0.1, 0.5));
  for (int64_t e = 0; e < b->envs; ++e) b->episode_start[b->row(e, 0)] = 1;
  b->truncated[b->row(0, b->steps - 1)] = 1;
}

}  // namespace

int RunNnBench(const std::vector<std::string>& args) {
  int reps = 5, act_calls = 20;
  bool torch = true, memory = true;
  std::string python = "/usr/bin/python3", script = "tests/reference/bench_torch.py";
  for (size_t i = 0; i < args.size(); ++i) {
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= args.size()) throw ConfigError(std::string(flag) + ": missing value");
      return args[++i];
    };
    if (args[i] == "--reps") reps = std::stoi(value("--reps"));
    else if (args[i] == "--act-calls") act_calls = std::stoi(value("--act-calls"));
    else if (args[i] == "--no-torch") torch = false;
    else if (args[i] == "--no-memory") memory = false;
    else if (args[i] == "--python") python = value("--python");
    else if (args[i] == "--torch-script") script = value("--torch-script");
    else if (args[i] == "--help") {
      std::printf("qs-bench nn [--reps N] [--act-calls N] [--no-torch] [--no-memory] [--python PATH] "
                  "[--torch-script PATH]\n");
      return 0;
    } else throw ConfigError("unknown flag " + args[i]);
  }
  RequireRange("--reps", reps, 1, 1000);
  RequireRange("--act-calls", act_calls, 1, 100000);
  const int threads = omp_get_max_threads();
  const std::string extra = "\"threads\": " + std::to_string(threads);
  const nn::PolicyNetConfig cfg;  // the thesis network
  const int64_t S = cfg.image_size, V = cfg.action_vector_size, H = cfg.lstm_hidden, A = cfg.n_actions;
  Rng rng(1);

  if (memory) {
    const double before = PeakRssMb();
    nn::PolicyNet net(cfg);
    PpoConfig pc;  // Table 4.1: 16 envs x 512 steps, 1024-sample minibatches, 2 epochs
    PpoUpdater updater(pc, &net);
    RolloutBatch batch;
    batch.Allocate(pc.n_envs(), pc.n_steps(), pc.seq_len(), S, V, H);
    FillRandomBatch(&batch, rng);
    const UpdateStats s = updater.Update(batch);
    if (s.skipped) throw std::runtime_error("benchmark update skipped: " + s.skip_reason);
    Print({"nn", "update_peak_rss", "MB", PeakRssMb(), "", 0, 0,
           extra + ", \"batch_steps\": " + std::to_string(batch.samples()) + ", \"rss_before_mb\": " +
               std::to_string(before)});
    Print({"nn", "update_seconds", "s", s.seconds, "", 0, 1, extra});
    Print({"nn", "update_samples_per_s", "samples/s", s.samples_per_s, "", 0, 1, extra});
  }

  std::map<std::string, double> base;
  if (torch) base = RunTorch(python, script, reps, act_calls, threads);
  auto report = [&](const std::string& metric, const std::string& unit, double value) {
    Line l{"nn", metric, unit, value, "", 0, reps, extra};
    const auto it = base.find(metric);
    if (it != base.end() && it->second > 0) {
      l.baseline = "torch_" + metric;
      l.ratio = value / it->second;
      l.extra += ", \"baseline_value\": " + std::to_string(it->second);
    }
    Print(l);
  };

  nn::PolicyNet net(cfg);
  {  // Training minibatch: 16 sequences x 64 steps, time-major, one episode boundary.
    const int64_t T = 64, B = 16, N = T * B;
    std::vector<uint8_t> obs(N * 3 * S * S), starts(N, 0);
    for (auto& v : obs) v = static_cast<uint8_t>(rng.NextU64());
    starts[(T / 2) * B] = 1;
    std::vector<float> av(N * V), h0(B * H, 0.0f), c0(B * H, 0.0f), old_logp(N, -1.79f), adv(N), ret(N);
    for (auto& v : av) v = static_cast<float>(rng.Uniform());
    for (auto& v : adv) v = static_cast<float>(rng.Uniform(-1, 1));
    for (auto& v : ret) v = static_cast<float>(rng.Uniform(-1, 1));
    std::vector<int32_t> actions(N);
    for (auto& v : actions) v = static_cast<int32_t>(rng.Below(A));
    std::vector<float> dlogits(N * A), dvalues(N);
    Adam adam(net.num_params(), AdamConfig{});
    auto step = [&] {
      net.Evaluate({nn::PackedObs(obs.data(), av.data(), S), starts.data(), h0.data(), c0.data(), T, B});
      PpoLoss<float>(PpoLossConfig{}, N, A, net.logits(), net.values(), actions.data(), old_logp.data(), adv.data(),
                     ret.data(), dlogits.data(), dvalues.data());
      net.ZeroGrad();
      net.Backward(dlogits.data(), dvalues.data());
      ClipGradNorm(net.grads(), net.num_params(), 0.5);
      adam.Step(net.params(), net.grads(), 2.5e-4f);
    };
    step();  // warm-up: workspaces
    std::vector<double> rates;
    for (int r = 0; r < reps; ++r) {
      const double t0 = NowSeconds();
      step();
      rates.push_back(N / (NowSeconds() - t0));
    }
    report("train_samples_per_s", "samples/s", Median(rates));
  }
  for (int64_t K : {int64_t{1}, int64_t{16}}) {
    std::vector<uint8_t> obs(K * 3 * S * S), starts(K, 0);
    for (auto& v : obs) v = static_cast<uint8_t>(rng.NextU64());
    std::vector<float> av(K * V, 0.5f), h(K * H, 0.0f), c(K * H, 0.0f), logp(K), value(K);
    std::vector<int32_t> action(K);
    Rng act_rng(2);
    auto act = [&] {
      net.Act({nn::PackedObs(obs.data(), av.data(), S), starts.data(), h.data(), c.data(), K},
              {h.data(), c.data(), action.data(), logp.data(), value.data(), nullptr}, nn::ActMode::kSample,
              &act_rng);
    };
    act();
    std::vector<double> rates;
    for (int r = 0; r < reps; ++r) {
      const double t0 = NowSeconds();
      for (int i = 0; i < act_calls; ++i) act();
      rates.push_back(K * act_calls / (NowSeconds() - t0));
    }
    report("act_steps_per_s_b" + std::to_string(K), "steps/s", Median(rates));
  }
  return 0;
}

}  // namespace qs::bench

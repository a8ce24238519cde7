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
// shapes, same thread count) and the ratio. The PyTorch process runs beside this one as a server
// and the repetitions alternate (ours, PyTorch, ours, ...), so that load from other processes on
// a shared machine falls on both alike; each figure is the median of its own repetitions.
// update_peak_rss:       peak resident memory of the process through one PpoUpdater::Update over
//                        an 8,192-step batch (16 envs x 512 steps, 2 epochs of 1024-sample
//                        minibatches), measured first, so that nothing else has raised the peak;
//                        with update_seconds and update_samples_per_s of that update.
#include <omp.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/config/text_config.h"
#include "common/nn/policy_net.h"
#include "common/random.h"
#include "deploy/bench/benches.h"
#include "deploy/bench/random_batch.h"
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

// tests/reference/bench_torch.py --serve as a child process: one command line in, "seconds S" out.
class TorchServer {
 public:
  TorchServer(const std::string& python, const std::string& script, int threads, int act_calls) {
    int to_child[2], from_child[2];
    if (pipe(to_child) != 0 || pipe(from_child) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(to_child[0], 0);
      dup2(from_child[1], 1);
      close(to_child[1]);
      close(from_child[0]);
      const std::string t = std::to_string(threads), a = std::to_string(act_calls);
      execl(python.c_str(), python.c_str(), script.c_str(), "--serve", "--threads", t.c_str(), "--act-calls",
            a.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    close(to_child[0]);
    close(from_child[1]);
    in_ = fdopen(to_child[1], "w");
    out_ = fdopen(from_child[0], "r");
    char line[256];
    ok_ = pid_ > 0 && out_ && std::fgets(line, sizeof line, out_) && std::string(line).rfind("ready", 0) == 0;
    if (!ok_) std::fprintf(stderr, "qs-bench nn: %s %s did not start; no PyTorch baseline\n", python.c_str(),
                           script.c_str());
  }
  ~TorchServer() {
    if (in_) {
      std::fprintf(in_, "quit\n");
      std::fclose(in_);
    }
    if (out_) std::fclose(out_);
    if (pid_ > 0) waitpid(pid_, nullptr, 0);
  }
  bool ok() const { return ok_; }
  // Seconds of one repetition of cmd ("train", "act 16"), or -1 if the server failed.
  double Time(const std::string& cmd) {
    if (!ok_) return -1;
    std::fprintf(in_, "%s\n", cmd.c_str());
    std::fflush(in_);
    char line[256];
    double t;
    if (!std::fgets(line, sizeof line, out_) || std::sscanf(line, "seconds %lf", &t) != 1) {
      ok_ = false;
      std::fprintf(stderr, "qs-bench nn: PyTorch server stopped answering\n");
      return -1;
    }
    return t;
  }

 private:
  pid_t pid_ = -1;
  FILE* in_ = nullptr;
  FILE* out_ = nullptr;
  bool ok_ = false;
};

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

  std::unique_ptr<TorchServer> torch_server;
  if (torch) torch_server = std::make_unique<TorchServer>(python, script, threads, act_calls);
  // Alternates ours and PyTorch's repetitions (ours first on even reps, second on odd ones) and
  // prints the median rate of each: rate = work / seconds.
  auto measure = [&](const std::string& metric, const std::string& unit, double work, const std::function<void()>& ours,
                     const std::string& torch_cmd) {
    std::vector<double> mine, theirs;
    for (int r = 0; r < reps; ++r) {
      for (int side = 0; side < 2; ++side) {
        if ((side == 0) == (r % 2 == 0)) {
          const double t0 = NowSeconds();
          ours();
          mine.push_back(work / (NowSeconds() - t0));
        } else if (torch_server && torch_server->ok()) {
          const double t = torch_server->Time(torch_cmd);
          if (t > 0) theirs.push_back(work / t);
        }
      }
    }
    Line l{"nn", metric, unit, Median(mine), "", 0, reps, extra};
    if (!theirs.empty()) {
      const double base = Median(theirs);
      l.baseline = "torch_" + metric;
      l.ratio = l.value / base;
      l.extra += ", \"baseline_value\": " + std::to_string(base);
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
    measure("train_samples_per_s", "samples/s", static_cast<double>(N), step, "train");
  }
  for (int64_t K : {int64_t{1}, int64_t{16}}) {
    std::vector<uint8_t> obs(K * 3 * S * S), starts(K, 0);
    for (auto& v : obs) v = static_cast<uint8_t>(rng.NextU64());
    std::vector<float> av(K * V, 0.5f), h(K * H, 0.0f), c(K * H, 0.0f), logp(K), value(K);
    std::vector<int32_t> action(K);
    Rng act_rng(2);
    auto act = [&] {
      for (int i = 0; i < act_calls; ++i)
        net.Act({nn::PackedObs(obs.data(), av.data(), S), starts.data(), h.data(), c.data(), K},
                {h.data(), c.data(), action.data(), logp.data(), value.data(), nullptr}, nn::ActMode::kSample,
                &act_rng);
    };
    act();
    measure("act_steps_per_s_b" + std::to_string(K), "steps/s", static_cast<double>(K * act_calls), act,
            "act " + std::to_string(K));
  }
  return 0;
}

}  // namespace qs::bench

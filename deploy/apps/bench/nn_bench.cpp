// qs-bench nn: the thesis policy network and a PPO update, in fp32 and bf16 (network.precision)
// beside PyTorch in the same run.
//
//   qs-bench nn [--reps N] [--act-calls N] [--precision fp32|bf16|both] [--no-torch] [--no-memory]
//               [--no-peak] [--python PATH] [--torch-script PATH]
//
// --precision both (the default where the CPU has AVX512_BF16, else fp32) measures each figure
// for an fp32 and a bf16 network in alternating repetitions; the bf16 line ("..._bf16") has the
// fp32 figure as its baseline and the ratio, and "torch_ratio" against PyTorch.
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
//                        with update_seconds and update_samples_per_s of that update. Each
//                        precision's update runs in a child process of its own (fork), so that
//                        each peak is its own.
// peak_fp32_macs_per_s, peak_bf16_macs_per_s: register-only vfmadd231ps / vdpbf16ps loops on one
//                        core (deploy/apps/bench/peak_loop.h), multiply-adds per second.
// gemm_macs_per_s_fp32, gemm_macs_per_s_bf16: one core's product of the encoder FC's shape in the
//                        update ([1024, 3136] x [3136, 256]), Eigen and oneDNN bf16, with the
//                        peak of its precision as the baseline: the ratio is the fraction of peak.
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

#include "common/cli.h"
#include "common/config/text_config.h"
#include "common/nn/gemm.h"
#include "common/nn/policy_net.h"
#include "common/nn/precision.h"
#include "common/random.h"
#include "deploy/apps/bench/bench_cli.h"
#include "deploy/apps/bench/benches.h"
#include "deploy/apps/bench/peak_loop.h"
#include "deploy/apps/bench/random_batch.h"
#include "deploy/apps/bench/report.h"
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

struct UpdateMemory {
  double peak_rss_mb = 0, rss_before_mb = 0, seconds = 0, samples_per_s = 0;
};

// One PpoUpdater::Update over the Table 4.1 batch in a child process: its peak resident memory.
UpdateMemory MeasureUpdateMemory(nn::Precision precision) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid == 0) {
    // The child: it never returns into the parent's code, not even by an exception.
    try {
      close(fds[0]);
      UpdateMemory m;
      m.rss_before_mb = PeakRssMb();
      nn::PolicyNetConfig cfg;
      cfg.precision = precision;
      nn::PolicyNet net(cfg);
      PpoConfig pc;  // Table 4.1: 16 envs x 512 steps, 1024-sample minibatches, 2 epochs
      PpoUpdater updater(pc, &net);
      RolloutBatch batch;
      batch.Allocate(pc.n_envs(), pc.n_steps(), pc.seq_len(), cfg.image_size, cfg.action_vector_size,
                     cfg.state_size());
      Rng rng(1);
      FillRandomBatch(&batch, rng);
      const UpdateStats s = updater.Update(batch);
      m.peak_rss_mb = s.skipped ? -1 : PeakRssMb();
      m.seconds = s.seconds;
      m.samples_per_s = s.samples_per_s;
      const bool ok = write(fds[1], &m, sizeof m) == static_cast<ssize_t>(sizeof m);
      _exit(ok && !s.skipped ? 0 : 1);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "qs-bench nn: the memory child failed: %s\n", e.what());
      _exit(1);
    }
  }
  close(fds[1]);
  UpdateMemory m;
  const bool got = pid > 0 && read(fds[0], &m, sizeof m) == static_cast<ssize_t>(sizeof m);
  close(fds[0]);
  int status = 0;
  if (pid > 0) waitpid(pid, &status, 0);
  if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(std::string("benchmark update (") + nn::PrecisionName(precision) + ") failed");
  return m;
}

}  // namespace

int RunNnBench(const std::vector<std::string>& args) {
  CommandLine cli("qs-bench nn", "The policy network's forward, backward and PPO update, against the PyTorch twin of it.");
  cli.AddFlag("--reps", "N", "repetitions of each measurement", "5");
  cli.AddFlag("--act-calls", "N", "Act calls per repetition", "20");
  cli.AddFlag("--precision", "P", "fp32 | bf16 | both (unless given: both where the CPU has AVX512_BF16, else fp32)");
  cli.AddSwitch("--no-torch", "skip the PyTorch baseline");
  cli.AddSwitch("--no-memory", "skip the peak-memory figures");
  cli.AddSwitch("--no-peak", "skip the peak-FLOP/s loop");
  cli.AddFlag("--python", "PATH", "the interpreter of the PyTorch baseline", "/usr/bin/python3");
  // The PyTorch twin lives with the reference network it measures (tests/reference); its place in
  // the source tree is fixed at build time, so qs-bench runs from any folder.
  cli.AddFlag("--torch-script", "PATH", "the PyTorch baseline's script (unless given: the source tree's tests/reference/bench_torch.py)");
  if (!ParseSubcommand(&cli, args)) return 0;
  const int reps = cli.GetInt("--reps"), act_calls = cli.GetInt("--act-calls");
  const bool torch = !cli.GetSwitch("--no-torch"), memory = !cli.GetSwitch("--no-memory"), peak = !cli.GetSwitch("--no-peak");
  const std::string python = cli.Get("--python");
  const std::string script = cli.Has("--torch-script") ? cli.Get("--torch-script") : std::string(QS_TORCH_BENCH_SCRIPT);
  const std::string precision = cli.Has("--precision") ? cli.Get("--precision") : (nn::CpuHasBf16() ? "both" : "fp32");
  RequireRange("--reps", reps, 1, 1000);
  RequireRange("--act-calls", act_calls, 1, 100000);
  std::vector<nn::Precision> precisions;
  if (precision == "both") precisions = {nn::Precision::kFp32, nn::Precision::kBf16};
  else precisions = {nn::ParsePrecision("--precision", precision)};
  for (nn::Precision p : precisions)
    if (nn::RunnablePrecision(p) != p) throw ConfigError("--precision " + precision + ": this CPU has no AVX512_BF16");
  const bool both = precisions.size() == 2;
  // fp32 figures keep their names; bf16 ones get "_bf16" (with fp32 as the baseline when both run).
  auto name = [&](const std::string& metric, nn::Precision p) {
    return p == nn::Precision::kBf16 ? metric + "_bf16" : metric;
  };
  const int threads = omp_get_max_threads();
  const std::string extra = "\"threads\": " + std::to_string(threads);
  const nn::PolicyNetConfig thesis;  // the thesis network
  const int64_t S = thesis.image_size, V = thesis.action_vector_size, H = thesis.lstm_hidden, A = thesis.n_actions;
  Rng rng(1);

  if (memory) {
    std::vector<UpdateMemory> m;
    for (nn::Precision p : precisions) m.push_back(MeasureUpdateMemory(p));
    for (size_t i = 0; i < precisions.size(); ++i) {
      const bool vs_fp32 = both && i == 1;
      const std::string e = extra + ", \"rss_before_mb\": " + std::to_string(m[i].rss_before_mb);
      Print({"nn", name("update_peak_rss", precisions[i]), "MB", m[i].peak_rss_mb, vs_fp32 ? "update_peak_rss" : "",
             vs_fp32 ? m[i].peak_rss_mb / m[0].peak_rss_mb : 0, 0, e + ", \"batch_steps\": 8192"});
      Print({"nn", name("update_seconds", precisions[i]), "s", m[i].seconds, vs_fp32 ? "update_seconds" : "",
             vs_fp32 ? m[i].seconds / m[0].seconds : 0, 1, extra});
      Print({"nn", name("update_samples_per_s", precisions[i]), "samples/s", m[i].samples_per_s,
             vs_fp32 ? "update_samples_per_s" : "", vs_fp32 ? m[i].samples_per_s / m[0].samples_per_s : 0, 1, extra});
    }
  }

  if (peak) {
    // One core: the register-only ceilings, then one GEMM of the update's encoder FC shape.
    omp_set_num_threads(1);
    const double fma = Fp32FmaPeak(0.5), dot = Bf16DotPeak(0.5);
    Print({"nn", "peak_fp32_macs_per_s", "MAC/s", fma, "", 0, 1, "\"threads\": 1"});
    if (dot > 0) Print({"nn", "peak_bf16_macs_per_s", "MAC/s", dot, "peak_fp32_macs_per_s", dot / fma, 1, "\"threads\": 1"});
    const int64_t m = 1024, k = 3136, n = 256;
    std::vector<float> a(m * k), b(n * k), c(m * n);
    for (auto& v : a) v = static_cast<float>(rng.Uniform(-1, 1));
    for (auto& v : b) v = static_cast<float>(rng.Uniform(-1, 1));
    for (nn::Precision p : precisions) {
      const nn::GemmMode mode{p == nn::Precision::kBf16, nullptr};
      auto gemm = [&] {
        nn::GemmSerial(nn::Mat(c.data(), m, n), nn::Mat(a.data(), m, k), nn::Mat(b.data(), n, k).transpose(), false,
                       mode);
      };
      gemm();
      std::vector<double> rates;
      for (int r = 0; r < reps; ++r) {
        const double t0 = NowSeconds();
        gemm();
        rates.push_back(static_cast<double>(m) * n * k / (NowSeconds() - t0));
      }
      const bool bf16 = p == nn::Precision::kBf16;
      Print({"nn", bf16 ? "gemm_macs_per_s_bf16" : "gemm_macs_per_s_fp32", "MAC/s", Median(rates),
             bf16 ? "peak_bf16_macs_per_s" : "peak_fp32_macs_per_s", Median(rates) / (bf16 ? dot : fma), reps,
             "\"threads\": 1, \"shape\": \"[1024, 3136] x [3136, 256]\""});
    }
    omp_set_num_threads(threads);
  }

  std::unique_ptr<TorchServer> torch_server;
  if (torch) torch_server = std::make_unique<TorchServer>(python, script, threads, act_calls);
  // Alternates the contenders' repetitions (ours per precision, then PyTorch; the order rotates
  // each repetition) and prints each precision's median rate = work / seconds.
  auto measure = [&](const std::string& metric, const std::string& unit, double work,
                     const std::vector<std::function<void()>>& ours, const std::string& torch_cmd) {
    std::vector<std::vector<double>> mine(ours.size());
    std::vector<double> theirs;
    const int contenders = static_cast<int>(ours.size()) + 1;
    for (int r = 0; r < reps; ++r) {
      for (int j = 0; j < contenders; ++j) {
        const int who = (j + r) % contenders;
        if (who < static_cast<int>(ours.size())) {
          const double t0 = NowSeconds();
          ours[who]();
          mine[who].push_back(work / (NowSeconds() - t0));
        } else if (torch_server && torch_server->ok()) {
          const double t = torch_server->Time(torch_cmd);
          if (t > 0) theirs.push_back(work / t);
        }
      }
    }
    const double torch_rate = theirs.empty() ? 0 : Median(theirs);
    for (size_t i = 0; i < ours.size(); ++i) {
      Line l{"nn", name(metric, precisions[i]), unit, Median(mine[i]), "", 0, reps, extra};
      if (both && i == 1) {
        l.baseline = metric;
        l.ratio = l.value / Median(mine[0]);
        if (torch_rate > 0) l.extra += ", \"torch_ratio\": " + std::to_string(l.value / torch_rate);
      } else if (torch_rate > 0) {
        l.baseline = "torch_" + metric;
        l.ratio = l.value / torch_rate;
      }
      if (torch_rate > 0) l.extra += ", \"torch_value\": " + std::to_string(torch_rate);
      Print(l);
    }
  };

  std::vector<std::unique_ptr<nn::PolicyNet>> nets;
  for (nn::Precision p : precisions) {
    nn::PolicyNetConfig cfg = thesis;
    cfg.precision = p;
    nets.push_back(std::make_unique<nn::PolicyNet>(cfg));
  }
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
    std::vector<std::unique_ptr<Adam>> adams;
    std::vector<std::function<void()>> steps;
    for (auto& net_ptr : nets) {
      nn::PolicyNet& net = *net_ptr;
      adams.push_back(std::make_unique<Adam>(net.num_params(), AdamConfig{}));
      Adam& adam = *adams.back();
      steps.push_back([&, &net = net, &adam = adam] {
        net.Evaluate({nn::PackedObs(obs.data(), av.data(), S), starts.data(), h0.data(), c0.data(), T, B});
        PpoLoss<float>(PpoLossConfig{}, N, A, net.logits(), net.values(), actions.data(), old_logp.data(), adv.data(),
                       ret.data(), dlogits.data(), dvalues.data());
        net.ZeroGrad();
        net.Backward(dlogits.data(), dvalues.data());
        ClipGradNorm(net.grads(), net.num_params(), 0.5);
        adam.Step(net.params(), net.grads(), 2.5e-4f);
      });
      steps.back()();  // warm-up: workspaces, oneDNN primitives
    }
    measure("train_samples_per_s", "samples/s", static_cast<double>(N), steps, "train");
  }
  for (int64_t K : {int64_t{1}, int64_t{16}}) {
    std::vector<uint8_t> obs(K * 3 * S * S), starts(K, 0);
    for (auto& v : obs) v = static_cast<uint8_t>(rng.NextU64());
    std::vector<float> av(K * V, 0.5f), h(K * H, 0.0f), c(K * H, 0.0f), logp(K), value(K);
    std::vector<int32_t> action(K);
    Rng act_rng(2);
    std::vector<std::function<void()>> acts;
    for (auto& net_ptr : nets) {
      nn::PolicyNet& net = *net_ptr;
      acts.push_back([&, &net = net] {
        for (int i = 0; i < act_calls; ++i)
          net.Act({nn::PackedObs(obs.data(), av.data(), S), starts.data(), h.data(), c.data(), K},
                  {h.data(), c.data(), action.data(), logp.data(), value.data(), nullptr}, nn::ActMode::kSample,
                  &act_rng);
      });
      acts.back()();
    }
    measure("act_steps_per_s_b" + std::to_string(K), "steps/s", static_cast<double>(K * act_calls), acts,
            "act " + std::to_string(K));
  }
  return 0;
}

}  // namespace qs::bench

// qs-bench env: bare depth rendering against full SearchEnv steps, one core, same run.
//
//   qs-bench env [--scenario NAME] [--reps N] [--env-steps N] [--envs N]
//
// render_frames_per_s: DepthCamera::Render alone at the poses the steps just visited (the same
//                      worlds, one scene each), one thread.
// step_per_s:          SearchEnv::Step with uniformly random actions (collision, render, sensor,
//                      belief, maps, observation), one thread; resets are timed separately.
//                      A step that does not move ("nothing", invalid moves) reuses the last
//                      depth image, so rendered_fraction says how many steps rendered.
// step_per_s_moving:   the same with only moving actions (forward, up, down, yaw): every valid
//                      step renders; the honest worst case for the ratio.
// ratio:               step rate / render_frames_per_s (goal >= 0.85).
// memory_per_env:      resident memory added per env by constructing and resetting --envs envs.
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "actor/env/search_env.h"
#include "common/cli.h"
#include "common/config/scenario.h"
#include "common/config/text_config.h"
#include "common/random.h"
#include "deploy/apps/bench/bench_cli.h"
#include "deploy/apps/bench/benches.h"
#include "deploy/apps/bench/report.h"

namespace qs::bench {
namespace {

long ResidentBytes() {
  std::ifstream in("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  in >> pages_total >> pages_resident;
  return pages_resident * sysconf(_SC_PAGESIZE);
}

}  // namespace

int RunEnvBench(const std::vector<std::string>& args) {
  CommandLine cli("qs-bench env", "Bare depth rendering against full SearchEnv steps, one core, in the same run.");
  cli.AddFlag("--scenario", "NAME", "single-room | multi-room | varying-doorway", "multi-room");
  cli.AddFlag("--reps", "N", "repetitions of each measurement", "5");
  cli.AddFlag("--env-steps", "N", "env steps per repetition", "2048");
  cli.AddFlag("--envs", "N", "envs built for the memory figure", "32");
  if (!ParseSubcommand(&cli, args)) return 0;
  const std::string scenario = cli.Get("--scenario");
  const int reps = cli.GetInt("--reps"), steps = cli.GetInt("--env-steps"), num_envs = cli.GetInt("--envs");
  RequireRange("--reps", reps, 1, 1000);
  RequireRange("--env-steps", steps, 16, 10000000);
  RequireRange("--envs", num_envs, 1, 4096);
  const ScenarioConfig sc = ScenarioPreset(scenario);
  const EnvConfig ec;
  const std::string tag = "\"scenario\": \"" + scenario + "\", \"threads\": 1";

  SearchEnv env(sc, ec);
  std::vector<float> depth(env.camera().num_pixels());
  std::vector<double> reset_ms;
  struct Variant {
    const char* metric;
    int num_actions;  // actions drawn uniformly from [0, num_actions): 5 excludes "nothing"
    std::vector<double> rate, rendered, render_rate;
  };
  Variant variants[2] = {{"step_per_s", kNumActions, {}, {}, {}}, {"step_per_s_moving", kNothing, {}, {}, {}}};
  // Steps and bare renders alternate in blocks of kBlock, so that both see the same machine load
  // (the machines are shared): the ratio stays meaningful even when the absolute rates wander.
  constexpr int kBlock = 32;
  for (int rep = 0; rep < reps; ++rep) {
    for (Variant& variant : variants) {
      Rng rng(100 + rep);
      uint64_t seed = 1 + rep * 1000;
      double t_reset = NowSeconds();
      env.Reset(seed);
      reset_ms.push_back(1e3 * (NowSeconds() - t_reset));
      auto scene = std::make_unique<EmbreeScene>(env.world());
      int resets = 0;
      const int64_t renders_before = env.renders();
      double stepping = 0, rendering = 0;
      std::vector<Pose> block;
      for (int t = 0; t < steps; t += kBlock) {
        block.clear();
        bool ended = false;
        const double t0 = NowSeconds();
        for (int i = 0; i < kBlock && t + i < steps && !ended; ++i) {
          const StepResult r = env.Step(static_cast<int>(rng.Below(variant.num_actions)));
          block.push_back(env.pose());
          ended = r.terminated || r.truncated;
        }
        stepping += NowSeconds() - t0;
        const double t1 = NowSeconds();
        for (const Pose& p : block) env.camera().Render(*scene, p, depth.data());
        rendering += NowSeconds() - t1;
        if (ended) {
          t_reset = NowSeconds();
          env.Reset(++seed);
          reset_ms.push_back(1e3 * (NowSeconds() - t_reset));
          scene = std::make_unique<EmbreeScene>(env.world());  // untimed: the baseline's own scene
          ++resets;
        }
        t -= kBlock - static_cast<int>(block.size());  // a block cut short by an episode end
      }
      variant.rate.push_back(steps / stepping);
      // Reset renders z_0 too; count only the renders made inside Step.
      variant.rendered.push_back(static_cast<double>(env.renders() - renders_before - resets) / steps);
      variant.render_rate.push_back(steps / rendering);
    }
  }
  const int width = ec.camera().width();
  for (const Variant& v : variants) {
    // The ratio is taken per repetition (same load), then the median.
    std::vector<double> ratios;
    for (size_t i = 0; i < v.rate.size(); ++i) ratios.push_back(v.rate[i] / v.render_rate[i]);
    const double render = Median(v.render_rate);
    const std::string suffix = v.num_actions == kNumActions ? "" : "_moving";
    Print({"env", "render_frames_per_s" + suffix, "frames/s", render, "", 0, reps,
           tag + ", \"resolution\": " + std::to_string(width)});
    Print({"env", "render_mrays_per_s" + suffix, "Mrays/s", render * width * ec.camera().height() / 1e6, "", 0, reps, tag});
    Print({"env", v.metric, "steps/s", Median(v.rate), "render_frames_per_s" + suffix, Median(ratios), reps,
           tag + ", \"rendered_fraction\": " + std::to_string(Median(v.rendered))});
  }
  Print({"env", "reset_ms", "ms", Median(reset_ms), "", 0, static_cast<int>(reset_ms.size()), tag});

  // Memory: construct and reset num_envs envs, measure the resident growth.
  const long before = ResidentBytes();
  {
    std::vector<std::unique_ptr<SearchEnv>> envs;
    for (int k = 0; k < num_envs; ++k) {
      envs.push_back(std::make_unique<SearchEnv>(sc, ec));
      envs.back()->Reset(5000 + k);
    }
    const long after = ResidentBytes();
    Print({"env", "memory_per_env", "KiB", (after - before) / 1024.0 / num_envs, "", 0, 0,
           tag + ", \"envs\": " + std::to_string(num_envs)});
  }
  return 0;
}

}  // namespace qs::bench

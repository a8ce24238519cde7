// qs-bench env: bare depth rendering against full SearchEnv steps, one core, same run.
//
//   qs-bench env [--scenario NAME] [--reps N] [--steps N] [--envs N]
//
// render_frames_per_s: DepthCamera::Render alone at the poses of a recorded random episode.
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
#include "actor/world/scenario.h"
#include "common/config.h"
#include "common/random.h"
#include "deploy/bench/benches.h"
#include "deploy/bench/report.h"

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
  std::string scenario = "multi-room";
  int reps = 5, steps = 2048, num_envs = 32;
  for (size_t i = 0; i < args.size(); ++i) {
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= args.size()) throw ConfigError(std::string(flag) + ": missing value");
      return args[++i];
    };
    if (args[i] == "--scenario") scenario = value("--scenario");
    else if (args[i] == "--reps") reps = std::stoi(value("--reps"));
    else if (args[i] == "--steps") steps = std::stoi(value("--steps"));
    else if (args[i] == "--envs") num_envs = std::stoi(value("--envs"));
    else if (args[i] == "--help") {
      std::printf("qs-bench env [--scenario NAME] [--reps N] [--steps N] [--envs N]\n");
      return 0;
    } else throw ConfigError("unknown flag " + args[i]);
  }
  RequireRange("--reps", reps, 1, 1000);
  RequireRange("--steps", steps, 16, 10000000);
  RequireRange("--envs", num_envs, 1, 4096);
  const ScenarioConfig sc = ScenarioPreset(scenario);
  const EnvConfig ec;
  const std::string tag = "\"scenario\": \"" + scenario + "\", \"threads\": 1";

  SearchEnv env(sc, ec);
  std::vector<float> depth(env.camera().num_pixels());
  std::vector<double> render_rate, reset_ms;
  struct Variant {
    const char* metric;
    int num_actions;  // actions drawn uniformly from [0, num_actions): 5 excludes "nothing"
    std::vector<double> rate, rendered;
  };
  Variant variants[2] = {{"step_per_s", kNumActions, {}, {}}, {"step_per_s_moving", kNothing, {}, {}}};
  for (int rep = 0; rep < reps; ++rep) {
    for (Variant& variant : variants) {
      Rng rng(100 + rep);
      uint64_t seed = 1 + rep * 1000;
      double t_reset = NowSeconds();
      env.Reset(seed);
      reset_ms.push_back(1e3 * (NowSeconds() - t_reset));
      std::vector<Pose> poses;
      std::vector<uint64_t> pose_seed;
      const int64_t renders_before = env.renders();
      double stepping = 0;
      for (int t = 0; t < steps; ++t) {
        const int action = static_cast<int>(rng.Below(variant.num_actions));
        const double t0 = NowSeconds();
        const StepResult r = env.Step(action);
        stepping += NowSeconds() - t0;
        poses.push_back(env.pose());
        pose_seed.push_back(seed);
        if (r.terminated || r.truncated) {
          t_reset = NowSeconds();
          env.Reset(++seed);
          reset_ms.push_back(1e3 * (NowSeconds() - t_reset));
        }
      }
      // Reset renders z_0 too; count only the renders made inside Step.
      const int64_t resets = static_cast<int64_t>(seed - (1 + rep * 1000));
      variant.rate.push_back(steps / stepping);
      variant.rendered.push_back(static_cast<double>(env.renders() - renders_before - resets) / steps);
      if (&variant != &variants[0]) continue;
      // Bare rendering at the same poses in the same worlds (one scene per world, built untimed).
      double rendering = 0;
      size_t i = 0;
      while (i < poses.size()) {
        SearchEnv world_env(sc, ec);
        world_env.Reset(pose_seed[i]);
        EmbreeScene scene(world_env.world());
        const uint64_t s = pose_seed[i];
        const double t0 = NowSeconds();
        size_t j = i;
        for (; j < poses.size() && pose_seed[j] == s; ++j) env.camera().Render(scene, poses[j], depth.data());
        rendering += NowSeconds() - t0;
        i = j;
      }
      render_rate.push_back(poses.size() / rendering);
    }
  }
  const double render = Median(render_rate);
  const int width = ec.camera().width();
  Print({"env", "render_frames_per_s", "frames/s", render, "", 0, reps, tag + ", \"resolution\": " + std::to_string(width)});
  Print({"env", "render_mrays_per_s", "Mrays/s", render * width * ec.camera().height() / 1e6, "", 0, reps, tag});
  for (const Variant& v : variants) {
    const double rate = Median(v.rate);
    Print({"env", v.metric, "steps/s", rate, "render_frames_per_s", rate / render, reps,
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

// qs-render: pictures of generated worlds and of one episode flown in each.
//
// For each scenario (default: all three presets) it generates the world of --seed, flies one
// episode with uniformly random actions, and writes to OUT/<scenario>/:
//   world.png               top-down plan (walls, blockers, boxes, targets, start pose)
//   depth_start.png         the first depth frame (168x168, near = bright)
//   observation_start.png   what the policy sees first: depth, local map, global map (84x84 each)
//   observation_end.png     the same at the last step
//   entropy_trajectory.png  the belief's entropy at the end with the flown trajectory
//   summary.txt             the world, the episode's return, H_mu and invalid actions
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>

#include <opencv2/imgproc.hpp>

#include "actor/env/search_env.h"
#include "actor/tools/draw.h"
#include "actor/world/generate_world.h"
#include "common/config/scenario.h"
#include "common/cli.h"
#include "common/config/run_config.h"
#include "common/error.h"
#include "common/logging.h"
#include "common/random.h"

namespace qs {
namespace {

cv::Mat ObservationStrip(const Observation& o) {
  cv::Mat strip;
  cv::hconcat(std::vector<cv::Mat>{DrawObservationImage(o.depth.data(), o.size, 3),
                                   DrawObservationImage(o.local_map.data(), o.size, 3),
                                   DrawObservationImage(o.global_map.data(), o.size, 3)},
              strip);
  return strip;
}

void RenderScenario(const RunConfig& cfg, const std::string& out_dir, uint64_t seed, int steps) {
  SearchEnv env(cfg.scenario(), cfg.env());
  const std::string name = env.scenario().has_preset() ? env.scenario().preset() : "custom";
  const std::string dir = out_dir + "/" + name;
  constexpr double kPxPerM = 60.0;
  env.Reset(seed);
  WritePng(dir + "/world.png", DrawWorldTopDown(env.world(), kPxPerM));
  cv::Mat depth = DrawDepth(env.depth().data(), env.camera().width(), env.camera().height(), cfg.env().camera().depth_max());
  cv::resize(depth, depth, cv::Size(), 2, 2, cv::INTER_NEAREST);
  WritePng(dir + "/depth_start.png", depth);
  WritePng(dir + "/observation_start.png", ObservationStrip(env.observation()));

  Rng rng(DeriveSeed(seed, 77));
  std::vector<Pose> poses{env.pose()};
  double ret = 0;
  int invalid = 0, t = 0;
  bool success = false;
  for (; t < steps && !env.done(); ++t) {
    const StepResult r = env.Step(static_cast<int>(rng.Below(kNumActions)));
    ret += r.reward;
    invalid += r.info.invalid;
    success = r.info.success;
    poses.push_back(env.pose());
  }
  WritePng(dir + "/observation_end.png", ObservationStrip(env.observation()));
  cv::Mat entropy = DrawEntropyTopDown(env.world(), env.belief(), kPxPerM);
  DrawTrajectory(poses, kPxPerM, env.world().size_y, &entropy);
  WritePng(dir + "/entropy_trajectory.png", entropy);

  std::ofstream summary(dir + "/summary.txt");
  summary << DescribeWorld(env.world()) << "\n"
          << "random episode: steps " << t << ", return " << ret << ", final H_mu " << env.belief().mean_entropy()
          << ", invalid actions " << invalid << ", success " << (success ? "yes" : "no") << "\n";
  if (!summary) throw IoError("cannot write " + dir + "/summary.txt");
  std::printf("%s: %s\n  wrote %s/{world,depth_start,observation_start,observation_end,entropy_trajectory}.png\n",
              name.c_str(), DescribeWorld(env.world()).c_str(), dir.c_str());
}

int Main(int argc, char** argv) {
  CommandLine cli("qs-render", "Generates worlds, flies one random episode in each, writes PNG pictures.");
  cli.AddFlag("--scenario", "NAME", "single-room | multi-room | varying-doorway (default: all three, or the config's)");
  cli.AddFlag("--seed", "S", "world seed", "1");
  cli.AddFlag("--episode-steps", "N", "steps of the random episode (at most env.max_steps)", "512");
  cli.AddFlag("--out", "DIR", "output folder", "runs/render");
  cli.AddRunConfigFlags();
  cli.AddLogLevelFlag();
  if (!cli.ParseUnlessHelp(argc, argv)) return 0;
  SetupLogging("qs-render", cli.Get("--log-level"));
  RunConfig cfg = cli.LoadRunConfig();
  const uint64_t seed = cli.GetU64("--seed");
  const int steps = cli.GetInt("--episode-steps");
  if (steps < 0) throw ConfigError("--episode-steps " + std::to_string(steps) + ": must be >= 0");
  std::vector<std::string> scenarios;
  if (cli.Has("--scenario")) scenarios = {cli.Get("--scenario")};
  else if (cfg.scenario().has_preset() || cfg.scenario().has_n_rooms()) scenarios = {""};
  else scenarios = ScenarioPresetNames();
  for (const auto& s : scenarios) {
    RunConfig c = cfg;
    if (!s.empty()) c.mutable_scenario()->set_preset(s);
    ValidateRunConfig(c);  // the one check every binary runs (common/config/run_config.h)
    RenderScenario(c, cli.Get("--out"), seed, steps);
  }
  return 0;
}

}  // namespace
}  // namespace qs

int main(int argc, char** argv) { return qs::RunMain("qs-render", qs::Main, argc, argv); }

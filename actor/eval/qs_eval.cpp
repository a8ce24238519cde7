// qs-eval: evaluates random, greedy or a policy checkpoint over seeded episodes (thesis ch. 5),
// and compares evaluations with the thesis's significance tests. See docs/evaluation.md.
//
//   qs-eval --policy greedy --scenario multi-room --episodes 200 [--seed-base S] [--out DIR] [--threads N]
//   qs-eval --policy models/multi-room [--argmax]      a network samples its actions unless --argmax
//   qs-eval compare DIR... [--out DIR]
//   qs-eval pool DIR... --name NAME [--out DIR]     several training seeds' evaluations as one method
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <thread>

#include "actor/eval/eval_command.h"
#include "actor/eval/results_io.h"
#include "common/config/scenario.h"
#include "common/cli.h"
#include "common/config/text_config.h"
#include "common/error.h"
#include "common/logging.h"
#include "common/process.h"

namespace qs {
namespace {

int Main(int argc, char** argv) {
  CommandLine cli("qs-eval",
                  "Evaluates a policy over seeded episodes of the full budget (CSV, JSON, markdown, plots, video);\n"
                  "`qs-eval compare DIR...` puts evaluations side by side with the significance tests;\n"
                  "`qs-eval pool DIR... --name NAME` pools training seeds' evaluations of the same worlds into one.");
  cli.AddFlag("--policy", "P", "random | greedy | a policy weights file (PolicyWeights) | a model folder (models/NAME: weights.pb + config.pbtxt)");
  cli.AddFlag("--scenario", "NAME", "single-room | multi-room | varying-doorway (default: the config's)");
  cli.AddFlag("--episodes", "N", "episodes (one world seed each)", "200");
  cli.AddFlag("--seed-base", "S", "first world seed (default: seeds.eval_base); the same for every method");
  cli.AddFlag("--out", "DIR", "output folder (evaluate, pool: results in DIR/<method>-<scenario>/; compare: optional)");
  cli.AddFlag("--threads", "N", "threads (default: all cores)");
  cli.AddFlag("--name", "NAME", "method name in tables and the folder name (default: random, greedy, checkpoint file stem)");
  cli.AddFlag("--batch", "K", "network: envs per batched Act call", "8");
  cli.AddFlag("--media", "N", "trajectory figure and MP4 video for the first N episodes", "1");
  cli.AddSwitch("--argmax", "network: take the most probable action instead of sampling (the headline results sample)");
  cli.AddFlag("--sample-seed", "S", "network: seed of the sampling streams (one per episode, with its world seed)", "1");
  cli.AddSwitch("--no-plots", "skip the gnuplot figures");
  cli.AddFlag("--nice", "N", "scheduling niceness, 0..19 (qs-train --eval-every evaluates at 19)", "0");
  cli.AddSwitch("--trace", "also write steps.csv: every step's action, pose and, for an invalid action, what it hit");
  cli.AddRunConfigFlags();
  cli.AddLogLevelFlag();
  if (!cli.ParseUnlessHelp(argc, argv)) return 0;
  SetupLogging("qs-eval", cli.Get("--log-level"));
  SetNiceness(cli.GetInt("--nice"));  // before any evaluation thread exists
  const auto& pos = cli.positional();
  std::vector<std::string> warnings;
  if (!pos.empty() && pos[0] == "pool") {
    if (cli.Has("--policy")) throw ConfigError("pool takes result folders, not --policy");
    PoolOptions p;
    p.dirs.assign(pos.begin() + 1, pos.end());
    if (cli.Has("--name")) p.name = cli.Get("--name");
    if (cli.Has("--out")) p.out = cli.Get("--out");
    const EvaluateResult r = Pool(p);
    std::cout << FormatTable({r.summary});
    std::printf("\n%d episodes of %zu evaluations pooled; wrote %s/\n", r.summary.episodes, p.dirs.size(), r.dir.c_str());
  } else if (!pos.empty()) {
    if (pos[0] != "compare") throw ConfigError("unknown command '" + pos[0] + "' (the commands are compare and pool; see --help)");
    if (cli.Has("--policy")) throw ConfigError("compare takes result folders, not --policy");
    CompareOptions c;
    c.dirs.assign(pos.begin() + 1, pos.end());
    if (cli.Has("--out")) c.out = cli.Get("--out");
    c.plots = !cli.GetSwitch("--no-plots");
    std::cout << Compare(c, &warnings);
    if (!c.out.empty()) std::printf("\nwrote %s/{compare.md,tests.csv,*_entropy.png,*_success.png}\n", c.out.c_str());
  } else {
    if (!cli.Has("--policy")) throw ConfigError("--policy: required (random, greedy or a checkpoint path; see --help)");
    EvaluateOptions o;
    o.policy.policy = cli.Get("--policy");
    o.config = cli.LoadRunConfig();
    if (std::filesystem::is_directory(o.policy.policy)) {
      // A shipped model folder (models/NAME): its weights, and its run's config unless --config
      // names another; the method is named after the folder unless --name says otherwise.
      const std::filesystem::path dir(o.policy.policy);
      o.policy.policy = cli.LoadModelFolder(o.policy.policy, &o.config);
      o.policy.name = (dir.filename().empty() ? dir.parent_path() : dir).filename().string();
    }
    if (cli.Has("--scenario")) {
      const std::string s = cli.Get("--scenario");
      ScenarioPreset(s);  // ConfigError naming the presets if unknown
      o.config.mutable_scenario()->set_preset(s);
    } else if (!o.config.scenario().has_preset() && !o.config.scenario().has_n_rooms()) {
      throw ConfigError("--scenario: required (single-room, multi-room or varying-doorway) unless the config sets one");
    }
    // Sampled by default: the mode of the thesis's headline rows and of every headline result here.
    o.policy.sample = !cli.GetSwitch("--argmax");
    o.policy.sample_seed = cli.GetU64("--sample-seed");
    o.policy.batch = cli.GetInt("--batch");
    if (cli.Has("--name")) o.policy.name = cli.Get("--name");
    o.episodes = cli.GetInt("--episodes");
    if (cli.Has("--seed-base")) {
      o.seed_base = cli.GetU64("--seed-base");
    }
    o.threads = cli.Has("--threads") ? cli.GetInt("--threads") : std::max(1u, std::thread::hardware_concurrency());
    if (cli.Has("--out")) o.out = cli.Get("--out");
    o.media_episodes = cli.GetInt("--media");
    o.plots = !cli.GetSwitch("--no-plots");
    o.trace = cli.GetSwitch("--trace");
    o.progress = ::isatty(STDERR_FILENO) != 0;
    const EvaluateResult r = Evaluate(o);
    std::cout << FormatTable({r.summary});
    std::printf("\n%d episodes in %.1f s (%.2f episodes/s, %d threads); wrote %s/\n", o.episodes, r.wall_seconds,
                o.episodes / std::max(1e-9, r.wall_seconds), o.threads, r.dir.c_str());
    warnings = r.warnings;
  }
  for (const auto& w : warnings) std::fprintf(stderr, "qs-eval: warning: %s\n", w.c_str());
  return 0;
}

}  // namespace
}  // namespace qs

int main(int argc, char** argv) {
  try {
    return qs::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qs-eval: %s\n", e.what());
    return 1;
  }
}

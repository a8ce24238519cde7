// The two qs-eval commands as library functions (the binary only parses flags), so tests can run
// them in-process.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "actor/eval/eval_policy.h"
#include "actor/eval/episode_record.h"
#include "proto/config.pb.h"

namespace qs {

struct EvaluateOptions {
  RunConfig config;           // scenario, env, seeds, network
  PolicySpec policy;
  int episodes = 200;
  std::optional<uint64_t> seed_base;  // first world seed; default config.seeds.eval_base
  int threads = 1;
  std::string out = "runs/eval";  // results go to <out>/<method>-<scenario>/
  int media_episodes = 1;     // trajectory figure + video for the first N episodes
  bool plots = true;
  bool trace = false;         // steps.csv: every step's action, pose and what an invalid move hit
  bool progress = false;      // progress bar on stderr
};

struct EvaluateResult {
  std::string dir;  // the committed output folder
  EvalSummary summary;
  double wall_seconds = 0.0;
  std::vector<std::string> warnings;  // e.g. gnuplot missing
};

// Validates everything first (scenario, env, policy/checkpoint, seeds, output folder), so bad
// input fails before any episode runs; writes into a staged folder and commits it when every
// file is written. Throws ConfigError / IoError with one-line messages.
EvaluateResult Evaluate(const EvaluateOptions& options);

struct CompareOptions {
  std::vector<std::string> dirs;
  std::string out;  // empty: print only
  bool plots = true;
};
// Returns the markdown; with out set, writes compare.md, tests.csv and per-scenario plots there.
std::string Compare(const CompareOptions& options, std::vector<std::string>* warnings);

}  // namespace qs

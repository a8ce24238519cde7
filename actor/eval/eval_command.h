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

// qs-eval pool: the evaluations of several training seeds of one method, on the same worlds, as
// one method: their episodes one after the other (episodes.csv), the summary of them all
// (summary.json, with "pooled_from": the methods pooled) and the curves. A pooled folder reads
// as any evaluation, so `compare` tests it and the tables show it.
struct PoolOptions {
  std::vector<std::string> dirs;  // evaluation folders (qs-eval --policy ... wrote them)
  std::string name;               // the pooled method's name
  std::string out = "runs/eval";  // the result goes to <out>/<name>-<scenario>/
};
// ConfigError unless there are one or more distinct folders of one scenario, beta and budget that
// ran the same worlds (seeds, in order); IoError naming a folder that cannot be read. (One folder
// pools to itself under the new name: a row of one seed so far.)
EvaluateResult Pool(const PoolOptions& options);

}  // namespace qs

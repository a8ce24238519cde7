#include "actor/eval/eval_command.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <vector>

#include "actor/eval/compare.h"
#include "actor/eval/episode_behaviour.h"
#include "actor/eval/episode_media.h"
#include "actor/eval/episode_trace.h"
#include "actor/eval/plots.h"
#include "actor/eval/results_io.h"
#include "actor/eval/runner.h"
#include "common/config/run_config.h"
#include "common/config/scenario.h"
#include "common/config/text_config.h"
#include "common/error.h"
#include "common/json.h"
#include "common/config/env_config.h"

namespace qs {
namespace {

std::string ScenarioName(const ScenarioConfig& s) { return s.has_preset() ? s.preset() : "custom"; }

void ProgressBar(int done, int total, double seconds) {
  constexpr int kWidth = 30;
  const int filled = total ? done * kWidth / total : kWidth;
  const double eta = done ? seconds * (total - done) / done : 0.0;
  std::fprintf(stderr, "\r[%s%s] %d/%d episodes  %.0f s  ETA %.0f s ", std::string(filled, '#').c_str(),
               std::string(kWidth - filled, '.').c_str(), done, total, seconds, eta);
  if (done == total) std::fputc('\n', stderr);
  std::fflush(stderr);
}

std::string SafeName(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  return s;
}

// Several observers of one episode, called in order.
class Observers final : public EpisodeObserver {
 public:
  void Add(std::unique_ptr<EpisodeObserver> o) { parts_.push_back(std::move(o)); }
  void OnReset(const SearchEnv& env) override {
    for (auto& p : parts_) p->OnReset(env);
  }
  void OnStep(const SearchEnv& env, int action, const StepResult& r) override {
    for (auto& p : parts_) p->OnStep(env, action, r);
  }
  void OnEnd(const SearchEnv& env) override {
    for (auto& p : parts_) p->OnEnd(env);
  }

 private:
  std::vector<std::unique_ptr<EpisodeObserver>> parts_;
};

}  // namespace

EvaluateResult Evaluate(const EvaluateOptions& o) {
  // Everything that can be wrong with the input is checked before the first episode.
  ValidateRunConfig(o.config);
  const ScenarioConfig scenario = ResolveScenario(o.config.scenario());
  if (o.threads < 1 || o.threads > 1024) throw ConfigError("--threads " + std::to_string(o.threads) + " is out of range: allowed 1 .. 1024");
  if (o.media_episodes < 0) throw ConfigError("--media " + std::to_string(o.media_episodes) + ": must be >= 0");
  const uint64_t first = o.seed_base.value_or(o.config.seeds().eval_base());
  EvalOptions run;
  run.scenario = scenario;
  run.env = o.config.env();
  run.seeds = EvalSeeds(o.config.seeds(), first, o.episodes);
  run.threads = o.threads;
  std::unique_ptr<PolicyFactory> factory = MakePolicyFactory(o.policy, o.config);
  const std::string name = SafeName(factory->name()) + "-" + ScenarioName(scenario);
  StagedDir dir((std::filesystem::path(o.out) / name).string());

  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  if (o.progress) run.progress = [&](int done, int total) { ProgressBar(done, total, seconds()); };
  const int media = std::min(o.media_episodes, o.episodes);
  std::vector<Behaviour> behaviour(run.seeds.size());  // one per episode, each filled by its own observer
  std::vector<std::vector<TraceRow>> trace(o.trace ? run.seeds.size() : 0);
  run.observer = [&](int i) -> std::unique_ptr<EpisodeObserver> {
    auto all = std::make_unique<Observers>();
    all->Add(std::make_unique<EpisodeBehaviour>(&behaviour[i]));
    if (o.trace) all->Add(std::make_unique<EpisodeTrace>(&trace[i]));
    if (i < media) {
      MediaOptions m;
      // Appended, not "_" + string: GCC 12 warns (-Wrestrict, a false positive) on that insert.
      const std::string suffix = media > 1 ? std::string("_").append(std::to_string(run.seeds[i])) : std::string();
      m.trajectory_png = dir.path() + "/trajectory" + suffix + ".png";
      m.video_mp4 = dir.path() + "/episode" + suffix + ".mp4";
      m.title = factory->name() + ", " + ScenarioName(scenario) + ", seed " + std::to_string(run.seeds[i]);
      all->Add(std::make_unique<EpisodeMedia>(m));
    }
    return all;
  };
  const std::vector<EpisodeRecord> records = RunEvaluation(run, *factory);
  EvaluateResult result;
  result.wall_seconds = seconds();
  result.summary = Summarize(factory->name(), ScenarioName(scenario), o.config.env().success_entropy(), records);

  WriteEpisodesCsv(dir.path() + "/episodes.csv", records);
  WriteBehaviourCsv(dir.path() + "/behaviour.csv", behaviour);
  if (o.trace) WriteTraceCsv(dir.path() + "/steps.csv", trace);
  WriteCurvesCsv(dir.path() + "/curves.csv", result.summary);
  // The failure analysis (episode_behaviour.h): of the episodes that did not succeed by the end,
  // how many were stuck, oscillated, or left a room unexplored (categories overlap).
  int failed = 0, stuck = 0, oscillating = 0, unexplored = 0;
  for (size_t i = 0; i < records.size(); ++i) {
    if (records[i].success()) continue;
    ++failed;
    stuck += IsStuck(behaviour[i]);
    oscillating += IsOscillating(behaviour[i]);
    unexplored += behaviour[i].rooms_unexplored() > 0;
  }
  char extra[640];
  std::snprintf(extra, sizeof extra,
                "  \"policy\": \"%s\",\n  \"threads\": %d,\n  \"wall_seconds\": %.3f,\n  \"episodes_per_second\": %.4f,\n"
                "  \"failures\": {\"episodes\": %d, \"stuck\": %d, \"oscillating\": %d, \"room_unexplored\": %d}",
                o.policy.policy == "random" || o.policy.policy == "greedy" ? o.policy.policy.c_str() : "checkpoint",
                o.threads, result.wall_seconds, o.episodes / std::max(1e-9, result.wall_seconds), failed, stuck,
                oscillating, unexplored);
  WriteSummaryJson(dir.path() + "/summary.json", result.summary, extra);
  RunConfig effective = o.config;
  *effective.mutable_scenario() = scenario;
  WriteTextFile(dir.path() + "/config.pbtxt", ToTextConfig(effective));
  WriteTextFile(dir.path() + "/table.md", FormatTable({result.summary}));
  if (o.plots) {
    const std::string why = PlotCurves({{factory->name(), "curves.csv"}}, ScenarioName(scenario), result.summary.beta, dir.path(), "curves");
    if (!why.empty()) result.warnings.push_back("plots skipped: " + why);
  }
  dir.Commit();
  result.dir = dir.final_path();
  return result;
}

std::string Compare(const CompareOptions& o, std::vector<std::string>* warnings) {
  if (o.dirs.empty()) throw ConfigError("compare: give one or more result folders (written by qs-eval --policy ...)");
  std::vector<MethodResult> results;
  for (const auto& d : o.dirs) results.push_back(LoadMethodResult(d));
  const std::vector<TestRow> tests = CompareMethods(results);
  const std::string md = FormatComparison(results, tests);
  if (o.out.empty()) return md;

  StagedDir dir(o.out);
  WriteTextFile(dir.path() + "/compare.md", md);
  std::string csv = "scenario,reference,method,success_p,steps_to_success_p,residual_entropy_p,invalid_actions_p,same_seeds\n";
  for (const TestRow& t : tests) {
    char buf[256];
    std::snprintf(buf, sizeof buf, ",%.6g,%.6g,%.6g,%.6g,%d\n", t.success_p, t.steps_p, t.residual_p, t.invalid_p, t.same_seeds ? 1 : 0);
    csv += t.scenario + "," + t.reference + "," + t.method + buf;
  }
  WriteTextFile(dir.path() + "/tests.csv", csv);
  if (o.plots) {
    std::vector<std::string> scenarios;
    for (const auto& r : results)
      if (std::find(scenarios.begin(), scenarios.end(), r.id.scenario) == scenarios.end()) scenarios.push_back(r.id.scenario);
    for (const auto& s : scenarios) {
      std::vector<PlotSeries> series;
      double beta = 0.05;
      for (const auto& r : results) {
        if (r.id.scenario != s) continue;
        // Curves recomputed from episodes.csv, so compare does not trust the folders' curves.csv.
        const std::string file = SafeName(r.id.method) + "-" + SafeName(s) + ".curves.csv";
        WriteCurvesCsv(dir.path() + "/" + file, r.summary);
        series.push_back({r.id.method, file});
        beta = r.id.beta;
      }
      const std::string why = PlotCurves(series, s, beta, dir.path(), SafeName(s));
      if (!why.empty() && warnings) warnings->push_back("plots skipped: " + why);
    }
  }
  dir.Commit();
  return md;
}

EvaluateResult Pool(const PoolOptions& o) {
  if (o.dirs.empty()) throw ConfigError("pool: give the evaluation folders of one method's training seeds");
  if (o.name.empty()) throw ConfigError("pool: --name NAME: required (the pooled method's name)");
  std::vector<MethodResult> parts;
  for (const auto& d : o.dirs) {
    MethodResult m = LoadMethodResult(d);  // first: an IoError names a folder that is not there
    for (const auto& p : parts)
      if (std::filesystem::equivalent(p.dir, d)) throw ConfigError("pool: " + d + " is given twice");
    parts.push_back(std::move(m));
  }
  const MethodResult& first = parts.front();
  std::vector<EpisodeRecord> records;
  std::string from;
  for (const MethodResult& m : parts) {
    // Pooling is for training seeds of one method: every part must have played the same worlds,
    // or the pooled rate would mix world sets that the tests then compare as one.
    auto differs = [&](const std::string& what) {
      return ConfigError("pool: " + m.dir + " " + what + " " + first.dir +
                         "; pool only one method's training seeds evaluated on the same worlds");
    };
    if (m.id.scenario != first.id.scenario) throw differs("is of scenario " + m.id.scenario + ", not " + first.id.scenario + " as");
    if (m.id.beta != first.id.beta) throw differs("has another success threshold (beta) than");
    if (m.summary.budget != first.summary.budget) throw differs("has another budget than");
    bool same_seeds = m.records.size() == first.records.size();
    for (size_t i = 0; same_seeds && i < m.records.size(); ++i) same_seeds = m.records[i].seed == first.records[i].seed;
    if (!same_seeds) throw differs("ran other world seeds than");
    records.insert(records.end(), m.records.begin(), m.records.end());
    from += (from.empty() ? "" : ", ") + JsonQuote(m.id.method);
  }
  EvaluateResult result;
  result.summary = Summarize(o.name, first.id.scenario, first.id.beta, records);
  StagedDir dir((std::filesystem::path(o.out) / (SafeName(o.name) + "-" + first.id.scenario)).string());
  WriteEpisodesCsv(dir.path() + "/episodes.csv", records);
  WriteCurvesCsv(dir.path() + "/curves.csv", result.summary);
  WriteSummaryJson(dir.path() + "/summary.json", result.summary,
                   "  \"policy\": \"pooled\",\n  \"pooled_from\": [" + from + "]");
  WriteTextFile(dir.path() + "/table.md", FormatTable({result.summary}));
  dir.Commit();
  result.dir = dir.final_path();
  return result;
}

}  // namespace qs

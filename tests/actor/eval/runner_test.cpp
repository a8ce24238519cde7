// The evaluation runner end to end on short budgets: full budget despite success, success step
// and return semantics, seeds, independence from the thread count, and Evaluate's files.
#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include <filesystem>

#include "actor/eval/eval_command.h"
#include "actor/eval/results_io.h"
#include "actor/eval/runner.h"
#include "common/config/scenario.h"
#include "common/error.h"
#include "common/nn/network_config.h"
#include "common/nn/policy_net.h"
#include "common/nn/weights_io.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {
namespace fs = std::filesystem;

EnvConfig SmallEnv(int max_steps, float beta) {
  EnvConfig e;
  e.mutable_camera()->set_width(84);
  e.mutable_camera()->set_height(84);
  e.mutable_camera()->set_pool(1);
  e.set_max_steps(max_steps);
  e.set_success_entropy(beta);
  return e;
}

std::vector<EpisodeRecord> RunEpisodes(const std::string& policy, int threads, float beta, int steps = 24) {
  EvalOptions o;
  o.scenario = ScenarioPreset("single-room");
  o.env = SmallEnv(steps, beta);
  o.seeds = {3, 4, 5};
  o.threads = threads;
  RunConfig cfg;
  PolicySpec spec;
  spec.policy = policy;
  auto factory = MakePolicyFactory(spec, cfg);
  return RunEvaluation(o, *factory);
}

TEST(Runner, RunsTheWholeBudgetAndRecordsTheFirstSuccess) {
  const std::vector<EpisodeRecord> base = RunEpisodes("greedy", 1, 0.05f);
  ASSERT_EQ(base.size(), 3u);
  EXPECT_EQ(base[0].seed, 3u);
  EXPECT_EQ(base[2].seed, 5u);
  for (const auto& r : base) {
    EXPECT_EQ(r.budget(), 24);
    EXPECT_FALSE(r.success());  // 24 steps are far too few for beta = 0.05
    EXPECT_EQ(r.invalid_actions, 0);  // greedy never collides
    EXPECT_DOUBLE_EQ(r.ret, r.ret_full);
  }
  // A beta the first episode crosses between steps 8 and 16: success is recorded at the first
  // step below it, and the episode still runs all 24 steps (the env is not terminated).
  const auto& h = base[0].h_mu;
  const float beta = 0.5f * (h[8] + h[16]);
  int expected = -1;
  for (int t = 0; t <= 24 && expected < 0; ++t)
    if (h[t] < beta) expected = t;
  const std::vector<EpisodeRecord> again = RunEpisodes("greedy", 1, beta);
  EXPECT_EQ(again[0].h_mu, h);  // beta does not change the flight
  EXPECT_EQ(again[0].success_step, expected);
  EXPECT_GT(expected, 8);
  EXPECT_LE(expected, 16);
  EXPECT_EQ(again[0].budget(), 24);
  // The return stops at success as a training episode would; the full-budget return goes on.
  EXPECT_NE(again[0].ret, again[0].ret_full);
  EXPECT_DOUBLE_EQ(again[0].ret_full, base[0].ret_full);
}

TEST(Runner, ResultsDoNotDependOnTheThreadCount) {
  for (const char* p : {"random", "greedy"}) {
    const auto a = RunEpisodes(p, 1, 0.05f, 12), b = RunEpisodes(p, 3, 0.05f, 12);
    // Sizes first: an empty result must not pass the loop below by having nothing to compare.
    ASSERT_EQ(a.size(), 3u) << p;  // seeds 3, 4, 5
    ASSERT_EQ(b.size(), a.size()) << p;
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].h_mu, b[i].h_mu) << p;
      EXPECT_EQ(a[i].invalid_actions, b[i].invalid_actions) << p;
    }
  }
}

// A sampled network episode depends only on its world seed (and --sample-seed): not on the
// thread count, the batch, or which other episodes share its group.
TEST(Runner, SampledEpisodesDependOnlyOnTheirWorldSeed) {
  const io::TempDir tmp;
  RunConfig cfg;
  NetworkConfig& net_cfg = *cfg.mutable_network();
  net_cfg.set_conv1_channels(2);
  net_cfg.set_conv2_channels(2);
  net_cfg.set_conv3_channels(2);
  net_cfg.set_encoder_features(8);
  net_cfg.set_action_features(4);
  net_cfg.set_lstm_hidden(8);
  net_cfg.set_head_hidden(4);
  nn::PolicyNetConfig pc = nn::FromProto(net_cfg);
  pc.init_seed = 5;
  nn::PolicyNet net(pc);
  // A flat policy: untrained logits scaled up would make sampling nearly argmax.
  for (const auto& t : net.layout().tensors())
    if (t.name == "actor.out.weight")
      for (int64_t i = 0; i < t.size(); ++i) net.params()[t.offset + i] = 0.0f;
  const std::string path = (fs::path(tmp.path()) / "w.pb").string();
  nn::SaveWeightsFile(path, nn::ToWeightsProto(net, 1));
  auto run = [&](std::vector<uint64_t> seeds, int threads, int batch, uint64_t sample_seed) {
    EvalOptions o;
    o.scenario = ScenarioPreset("single-room");
    o.env = SmallEnv(16, 0.05f);
    o.seeds = std::move(seeds);
    o.threads = threads;
    PolicySpec spec;
    spec.policy = path;
    spec.sample = true;
    spec.batch = batch;
    spec.sample_seed = sample_seed;
    auto factory = MakePolicyFactory(spec, cfg);
    return RunEvaluation(o, *factory);
  };
  const auto a = run({3, 4, 5, 6, 7}, 1, 2, 1), b = run({3, 4, 5, 6, 7}, 3, 3, 1), one = run({6}, 1, 1, 1),
             other = run({3, 4, 5, 6, 7}, 1, 2, 2);
  ASSERT_EQ(a.size(), 5u);
  int differs = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].h_mu, b[i].h_mu) << "seed " << a[i].seed;
    EXPECT_EQ(a[i].ret_full, b[i].ret_full) << "seed " << a[i].seed;
    differs += a[i].h_mu != other[i].h_mu;
  }
  EXPECT_EQ(one[0].h_mu, a[3].h_mu) << "episode 6 replayed alone";
  EXPECT_GT(differs, 0) << "--sample-seed changes nothing";
}

TEST(Runner, EvalSeedsStayInTheEvaluationRange) {
  SeedConfig s;  // [1, 100001)
  EXPECT_EQ(EvalSeeds(s, 1, 3), (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_THROW(EvalSeeds(s, 0, 3), ConfigError);
  EXPECT_THROW(EvalSeeds(s, 99999, 3), ConfigError);
  EXPECT_THROW(EvalSeeds(s, 1, 0), ConfigError);
}

TEST(Evaluate, WritesEveryFileIntoACommittedFolder) {
  const io::TempDir tmp;
  const fs::path out = fs::path(tmp.path()) / "out";  // not there yet: Evaluate makes it
  EvaluateOptions o;
  o.config.mutable_scenario()->set_preset("multi-room");
  *o.config.mutable_env() = SmallEnv(16, 0.05f);
  o.policy.policy = "random";
  o.episodes = 3;
  o.threads = 2;
  o.out = out.string();
  o.media_episodes = 1;
  const EvaluateResult r = Evaluate(o);
  EXPECT_EQ(r.dir, (out / "random-multi-room").string());
  for (const char* f : {"episodes.csv", "summary.json", "curves.csv", "table.md", "config.pbtxt", "trajectory.png", "episode.mp4"})
    EXPECT_TRUE(fs::exists(out / "random-multi-room" / f)) << f;
  if (r.warnings.empty()) {
    EXPECT_TRUE(fs::exists(out / "random-multi-room" / "curves_entropy.png"));
  }
  // The video reads back: H.264 (OpenMp4's first choice; libx264 comes with Debian's FFmpeg),
  // one frame per step of the full budget and the start.
  cv::VideoCapture video((out / "random-multi-room" / "episode.mp4").string());
  ASSERT_TRUE(video.isOpened());
  const int fourcc = static_cast<int>(video.get(cv::CAP_PROP_FOURCC));
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(&fourcc), 4), "avc1");
  int frames = 0;
  for (cv::Mat frame; video.read(frame);) ++frames;
  EXPECT_EQ(frames, 16 + 1);
  EXPECT_EQ(ReadEpisodesCsv((out / "random-multi-room" / "episodes.csv").string()).size(), 3u);
  // Only the committed folder is left: no staging folders.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++entries;
  EXPECT_EQ(entries, 1);

  // compare over two evaluations of the same worlds.
  EvaluateOptions g = o;
  g.policy.policy = "greedy";
  g.media_episodes = 0;
  g.plots = false;
  Evaluate(g);
  CompareOptions c;
  c.dirs = {(out / "greedy-multi-room").string(), (out / "random-multi-room").string()};
  c.out = (out / "cmp").string();
  std::vector<std::string> warnings;
  const std::string md = Compare(c, &warnings);
  EXPECT_NE(md.find("| multi-room | greedy |"), std::string::npos) << md;
  EXPECT_NE(md.find("| multi-room | greedy | random |"), std::string::npos) << md;
  EXPECT_TRUE(fs::exists(out / "cmp" / "compare.md"));
  EXPECT_TRUE(fs::exists(out / "cmp" / "tests.csv"));
}

}  // namespace
}  // namespace qs

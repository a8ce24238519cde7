// Baselines: the greedy's choice rule and tie-break, its agreement with PreviewAction on real
// worlds (max gain, never invalid, the step yields the previewed gain), and the random policy's
// uniformity and determinism.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "actor/baselines/greedy_policy.h"
#include "actor/baselines/random_policy.h"
#include "common/config/scenario.h"

namespace qs {
namespace {

using Previews = std::array<SearchEnv::Preview, kNumActions>;

Previews Gains(std::array<double, kNumActions> mi, std::array<bool, kNumActions> invalid = {}) {
  Previews p;
  for (int a = 0; a < kNumActions; ++a) p[a] = {invalid[a], mi[a]};
  return p;
}

// A smaller camera (84 px, no pooling) keeps these tests fast; the policy does not care.
EnvConfig SmallEnv(int max_steps) {
  EnvConfig e;
  e.mutable_camera()->set_width(84);
  e.mutable_camera()->set_height(84);
  e.mutable_camera()->set_pool(1);
  e.set_max_steps(max_steps);
  e.set_success_entropy(0.0f);
  return e;
}

TEST(GreedyChoose, TakesTheLargestValidGain) {
  EXPECT_EQ(GreedyChoose(Gains({1, 2, 3, 4, 5, 6})), kNothing);
  EXPECT_EQ(GreedyChoose(Gains({1, 9, 3, 4, 5, 6})), kUp);
  // The best gain is invalid: never chosen.
  EXPECT_EQ(GreedyChoose(Gains({9, 1, 3, 4, 5, 2}, {true, false, false, false, false, false})), kYawRight);
}

TEST(GreedyChoose, TieBreakFollowsThePreferenceOrder) {
  // All equal: forward first.
  EXPECT_EQ(GreedyChoose(Gains({0, 0, 0, 0, 0, 0})), kForward);
  // Forward invalid: yaw left, then yaw right, then up, then down, "nothing" last.
  EXPECT_EQ(GreedyChoose(Gains({0, 0, 0, 0, 0, 0}, {true, false, false, false, false, false})), kYawLeft);
  EXPECT_EQ(GreedyChoose(Gains({0, 1, 1, 0, 1, 1})), kYawRight);
  EXPECT_EQ(GreedyChoose(Gains({0, 1, 1, 0, 0, 1})), kUp);
  EXPECT_EQ(GreedyChoose(Gains({0, 0, 1, 0, 0, 1})), kDown);
  // Only "nothing" is valid (cannot move anywhere) or strictly best.
  EXPECT_EQ(GreedyChoose(Gains({5, 5, 5, 5, 5, 5}, {true, true, true, true, true, false})), kNothing);
  EXPECT_EQ(GreedyChoose(Gains({1, 1, 1, 1, 1, 1.5})), kNothing);
}

TEST(GreedyPolicy, PicksTheMaxGainActionAndNeverAnInvalidOne) {
  for (const char* scenario : {"multi-room", "varying-doorway"}) {
    SearchEnv env(ScenarioPreset(scenario), SmallEnv(60));
    env.Reset(11);
    int invalid_available = 0;
    for (int t = 0; t < 60; ++t) {
      // Independent previews of all six actions, then the decision.
      Previews mine;
      for (int a = 0; a < kNumActions; ++a) mine[a] = env.PreviewAction(a);
      const GreedyDecision d = GreedyDecide(env);
      for (int a = 0; a < kNumActions; ++a) {
        EXPECT_EQ(d.previews[a].invalid, mine[a].invalid);
        EXPECT_EQ(d.previews[a].mutual_information, mine[a].mutual_information);  // previews change nothing
        invalid_available += mine[a].invalid;
        if (!mine[a].invalid) EXPECT_LE(mine[a].mutual_information, d.gain) << "step " << t << " action " << a;
      }
      ASSERT_FALSE(mine[d.action].invalid);
      const StepResult r = env.Step(d.action);
      EXPECT_FALSE(r.info.invalid) << scenario << " step " << t;
      // Same scene, same belief, same noise stream: the step gains exactly what was previewed.
      EXPECT_NEAR(r.info.mutual_information, d.gain, 1e-9 * (1 + d.gain));
    }
    SCOPED_TRACE(scenario);
    EXPECT_GT(env.belief().mean_entropy(), 0.0);
  }
}

TEST(GreedyPolicy, IsDeterministic) {
  SearchEnv a(ScenarioPreset("single-room"), SmallEnv(20)), b(ScenarioPreset("single-room"), SmallEnv(20));
  a.Reset(5);
  b.Reset(5);
  for (int t = 0; t < 20; ++t) {
    const int x = GreedyAction(a), y = GreedyAction(b);
    ASSERT_EQ(x, y);
    a.Step(x);
    b.Step(y);
  }
  EXPECT_EQ(a.belief().mean_entropy(), b.belief().mean_entropy());
}

TEST(RandomPolicy, IsUniformOverTheSixActions) {
  RandomPolicy p(RandomPolicySeed(1));
  constexpr int kDraws = 60000;
  std::array<int, kNumActions> counts{};
  for (int i = 0; i < kDraws; ++i) {
    const int a = p.Act();
    ASSERT_GE(a, 0);
    ASSERT_LT(a, kNumActions);
    ++counts[a];
  }
  // Chi-square with 5 degrees of freedom: P(chi2 > 20.5) = 0.001.
  double chi2 = 0;
  const double expected = kDraws / 6.0;
  for (int c : counts) chi2 += (c - expected) * (c - expected) / expected;
  EXPECT_LT(chi2, 20.5);
  for (int c : counts) EXPECT_GT(c, 0);
}

TEST(RandomPolicy, DependsOnTheWorldSeedOnly) {
  RandomPolicy a(RandomPolicySeed(3)), b(RandomPolicySeed(3)), c(RandomPolicySeed(4));
  int same_ac = 0;
  for (int i = 0; i < 100; ++i) {
    const int x = a.Act();
    EXPECT_EQ(x, b.Act());
    same_ac += x == c.Act();
  }
  EXPECT_LT(same_ac, 40);  // independent streams agree about 1/6 of the time
}

}  // namespace
}  // namespace qs

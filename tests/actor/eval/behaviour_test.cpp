// EpisodeBehaviour on a real SearchEnv: the runs it measures and the per-room entropy it reports.
#include "actor/eval/episode_behaviour.h"

#include <gtest/gtest.h>

#include "actor/env/search_env.h"
#include "common/config/scenario.h"

namespace qs {
namespace {

TEST(EpisodeBehaviourTest, MeasuresOscillationStillnessAndInvalidRuns) {
  SearchEnv env(ScenarioPreset("single-room"), EnvConfig{});
  env.Reset(3);
  Behaviour b;
  EpisodeBehaviour obs(&b);
  obs.OnReset(env);
  auto step = [&](int a) { obs.OnStep(env, a, env.Step(a)); };
  for (int a : {kYawLeft, kYawRight, kYawLeft, kYawRight, kYawLeft}) step(a);  // on the spot, alternating
  EXPECT_EQ(b.longest_oscillation, 5);
  EXPECT_EQ(b.longest_still_run, 5);
  EXPECT_EQ(b.seed, 3u);
  step(kUp);
  step(kDown);  // a second, shorter alternation does not lower the longest
  EXPECT_EQ(b.longest_oscillation, 5);
  // Fly forward until the walls stop it: invalid moves do not move the drone.
  int invalid = 0;
  for (int k = 0; k < 200 && invalid < 4; ++k) {
    const StepResult r = env.Step(kForward);
    obs.OnStep(env, kForward, r);
    invalid = r.info.invalid ? invalid + 1 : 0;
  }
  ASSERT_EQ(invalid, 4) << "never reached a wall";
  EXPECT_GE(b.longest_invalid_run, 4);
  EXPECT_GE(b.longest_still_run, 4);
  EXPECT_EQ(b.steps, env.step_count());
  EXPECT_FALSE(IsOscillating(b));  // 5 < 16
  EXPECT_TRUE(IsOscillating(b, {0.25, 5}));
  EXPECT_EQ(IsStuck(b), b.longest_still_run >= 0.25 * b.steps);
}

TEST(EpisodeBehaviourTest, OneRoomsEntropyIsTheWholeFloorsMean) {
  SearchEnv env(ScenarioPreset("single-room"), EnvConfig{});
  env.Reset(5);
  Behaviour b;
  EpisodeBehaviour obs(&b);
  obs.OnReset(env);
  for (int k = 0; k < 12; ++k) obs.OnStep(env, kYawLeft, env.Step(kYawLeft));
  obs.OnEnd(env);
  ASSERT_EQ(b.room_entropy.size(), env.world().rooms.size());
  ASSERT_EQ(b.room_entropy.size(), 1u);
  EXPECT_NEAR(b.room_entropy[0], env.belief().mean_entropy(), 1e-4);
  EXPECT_LT(b.room_entropy[0], 1.0f);  // a full turn has seen something
}

TEST(EpisodeBehaviourTest, RoomsNotLookedIntoCountAsUnexplored) {
  SearchEnv env(ScenarioPreset("multi-room"), EnvConfig{});
  env.Reset(7);
  Behaviour b;
  EpisodeBehaviour obs(&b);
  obs.OnReset(env);
  obs.OnStep(env, kNothing, env.Step(kNothing));
  obs.OnEnd(env);
  ASSERT_EQ(b.room_entropy.size(), 4u);
  // One look from the start pose cannot see into all four rooms.
  EXPECT_GE(b.rooms_unexplored(), 1);
  for (float h : b.room_entropy) {
    EXPECT_GE(h, 0.0f);
    EXPECT_LE(h, 1.0f);
  }
}

}  // namespace
}  // namespace qs

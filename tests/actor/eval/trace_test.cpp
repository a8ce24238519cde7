// EpisodeTrace and FirstSolidHit: what an invalid move ran into, on hand-built and generated worlds.
#include "actor/eval/episode_trace.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "actor/env/search_env.h"
#include "common/config/scenario.h"
#include "tests/actor/test_world_builder.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

TEST(FirstSolidHitTest, NamesTheSolidTheSweptSphereTouchesFirst) {
  World w = testing::EmptyRoom();
  w.solids.push_back(testing::MakeSolid(SolidKind::kBox, {5.0f, 7.0f, 0.5f}, {0.5f, 0.5f, 0.5f}));
  const float r = 0.1f;
  // Free moves touch nothing.
  EXPECT_EQ(FirstSolidHit(w, {5, 5, 1.5f}, {5, 5.5f, 1.5f}, r), nullptr);
  // Into the box's side (its face at y = 6.5), into the ceiling (z = 3), into the floor, into a wall.
  const Solid* box = FirstSolidHit(w, {5, 6.0f, 0.5f}, {5, 6.45f, 0.5f}, r);
  ASSERT_NE(box, nullptr);
  EXPECT_STREQ(SolidKindName(box->kind), "box");
  EXPECT_STREQ(SolidKindName(FirstSolidHit(w, {5, 5, 2.7f}, {5, 5, 2.95f}, r)->kind), "ceiling");
  EXPECT_STREQ(SolidKindName(FirstSolidHit(w, {5, 5, 0.3f}, {5, 5, 0.05f}, r)->kind), "floor");
  EXPECT_STREQ(SolidKindName(FirstSolidHit(w, {9.7f, 5, 1.5f}, {9.95f, 5, 1.5f}, r)->kind), "outer-wall");
  // Over the box's top (z = 1) with room to spare: free; grazing it within the radius: the box.
  EXPECT_EQ(FirstSolidHit(w, {5, 6.0f, 1.2f}, {5, 7.0f, 1.2f}, r), nullptr);
  EXPECT_STREQ(SolidKindName(FirstSolidHit(w, {5, 6.0f, 1.05f}, {5, 7.0f, 1.05f}, r)->kind), "box");
  // Both the floor (0.09 m) and the box (its side 0.08 m away at the end) within the radius: the box.
  EXPECT_STREQ(SolidKindName(FirstSolidHit(w, {5, 6.3f, 0.09f}, {5, 6.42f, 0.09f}, r)->kind), "box");
}

TEST(EpisodeTraceTest, EveryStepIsRecordedAndEveryInvalidOneNamesWhatItHit) {
  SearchEnv env(ScenarioPreset("single-room"), EnvConfig{});
  env.Reset(11);
  std::vector<TraceRow> rows;
  EpisodeTrace trace(&rows);
  trace.OnReset(env);
  const Pose start = env.pose();
  // Climb until the ceiling stops it, then fly forward until something does.
  int invalid_up = 0, steps = 0;
  for (; steps < 100 && invalid_up == 0; ++steps) {
    const StepResult r = env.Step(kUp);
    trace.OnStep(env, kUp, r);
    invalid_up += r.info.invalid;
  }
  ASSERT_EQ(invalid_up, 1) << "never reached the ceiling";
  EXPECT_STREQ(rows.back().hit, "ceiling");
  EXPECT_GE(rows.back().pose.position.z(), start.position.z());
  int invalid_fwd = 0;
  for (int k = 0; k < 200 && invalid_fwd == 0; ++k, ++steps) {
    const StepResult r = env.Step(kForward);
    trace.OnStep(env, kForward, r);
    invalid_fwd += r.info.invalid;
  }
  ASSERT_EQ(invalid_fwd, 1);
  const std::set<std::string> kinds = {"ceiling", "outer-wall", "wall", "box"};  // near the ceiling: no floor
  EXPECT_TRUE(kinds.count(rows.back().hit)) << rows.back().hit;
  ASSERT_EQ(static_cast<int>(rows.size()), steps);
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].t, static_cast<int>(i) + 1);
    EXPECT_EQ(rows[i].seed, 11u);
    EXPECT_EQ(rows[i].invalid, rows[i].hit[0] != '\0') << i;
  }

  // The file: a header and one line per step, the invalid ones naming the solid.
  const io::TempDir tmp;
  const std::string path = tmp.path() + "/steps.csv";
  WriteTraceCsv(path, {rows});
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "seed,t,action,invalid,x,y,z,yaw,hit");
  int n = 0, ceiling = 0;
  while (std::getline(in, line)) {
    ++n;
    ceiling += line.size() > 8 && line.substr(line.size() - 8) == ",ceiling";
  }
  EXPECT_EQ(n, steps);
  EXPECT_GE(ceiling, 1);
}

}  // namespace
}  // namespace qs

#include "actor/world/floor_plan.h"

#include <gtest/gtest.h>

#include "common/config/scenario.h"
#include "common/error.h"
#include "tests/actor/world/world_checks.h"

namespace qs {
namespace {

TEST(FindSharedWallsTest, EdgesWithinToleranceAreOneWall) {
  // Two rooms side by side whose edges miss each other by 0.5 mm: one vertical wall.
  const std::vector<Rect> rooms = {{0, 0, 4.0f, 10}, {4.0005f, 2, 10, 6}};
  const auto walls = FindSharedWalls(rooms, 0.001f);
  ASSERT_EQ(walls.size(), 1u);
  EXPECT_TRUE(walls[0].vertical);
  EXPECT_EQ(walls[0].room_a, 0);
  EXPECT_EQ(walls[0].room_b, 1);
  EXPECT_NEAR(walls[0].line, 4.00025, 1e-6);
  EXPECT_FLOAT_EQ(walls[0].lo, 2);
  EXPECT_FLOAT_EQ(walls[0].hi, 6);
  // 1 cm apart is not a shared wall.
  EXPECT_TRUE(FindSharedWalls({{0, 0, 4, 10}, {4.01f, 2, 10, 6}}, 0.001f).empty());
}

TEST(FindSharedWallsTest, LowSideIsRoomAWhateverTheIndexOrder) {
  // Room 0 above room 1: the wall is horizontal with room 1 below (room_a).
  const auto walls = FindSharedWalls({{0, 5, 10, 10}, {3, 0, 8, 5}}, 0.001f);
  ASSERT_EQ(walls.size(), 1u);
  EXPECT_FALSE(walls[0].vertical);
  EXPECT_EQ(walls[0].room_a, 1);
  EXPECT_EQ(walls[0].room_b, 0);
  EXPECT_FLOAT_EQ(walls[0].line, 5);
  EXPECT_FLOAT_EQ(walls[0].lo, 3);
  EXPECT_FLOAT_EQ(walls[0].hi, 8);
}

TEST(FindSharedWallsTest, CornerContactIsNoWall) {
  EXPECT_TRUE(FindSharedWalls({{0, 0, 5, 5}, {5, 5, 10, 10}}, 0.001f).empty());
  // A 2x2 grid has 4 walls: the two diagonal pairs touch only at the centre.
  const auto walls = FindSharedWalls({{0, 0, 5, 5}, {0, 5, 5, 10}, {5, 0, 10, 5}, {5, 5, 10, 10}}, 0.001f);
  EXPECT_EQ(walls.size(), 4u);
}

TEST(RoomInteriorsTest, ShrinksOnlyInteriorSides) {
  const auto in = RoomInteriors({{0, 0, 4, 10}, {4, 0, 10, 10}}, 10, 10, 0.2f, 0.001f);
  ASSERT_EQ(in.size(), 2u);
  EXPECT_FLOAT_EQ(in[0].x0, 0);
  EXPECT_FLOAT_EQ(in[0].x1, 3.9f);
  EXPECT_FLOAT_EQ(in[0].y0, 0);
  EXPECT_FLOAT_EQ(in[0].y1, 10);
  EXPECT_FLOAT_EQ(in[1].x0, 4.1f);
  EXPECT_FLOAT_EQ(in[1].x1, 10);
}

TEST(FloorPlanTest, SingleRoomIsTheWholeFloorWithShellOnly) {
  ScenarioConfig cfg = ScenarioPreset("single-room");
  Rng rng(1);
  const FloorPlan plan = GenerateFloorPlan(cfg, rng);
  ASSERT_EQ(plan.rooms.size(), 1u);
  EXPECT_FLOAT_EQ(plan.rooms[0].x0, 0);
  EXPECT_FLOAT_EQ(plan.rooms[0].y0, 0);
  EXPECT_FLOAT_EQ(plan.rooms[0].x1, 10);
  EXPECT_FLOAT_EQ(plan.rooms[0].y1, 10);
  EXPECT_TRUE(plan.walls.empty());
  EXPECT_TRUE(plan.doorways.empty());
  EXPECT_EQ(plan.attempts, 1);
  ASSERT_EQ(plan.solids.size(), 6u);  // floor, ceiling, 4 outer walls
  for (const Solid& s : plan.solids) EXPECT_NE(s.kind, SolidKind::kWall);
}

TEST(FloorPlanTest, ShellIsClosedAndOutsideTheFreeVolume) {
  ScenarioConfig cfg = ScenarioPreset("multi-room");
  cfg.set_floor_x(8);
  cfg.set_floor_y(12);
  cfg.set_height(2.5f);
  Rng rng(3);
  const FloorPlan plan = GenerateFloorPlan(cfg, rng);
  const double fx = 8, fy = 12, h = 2.5, t = cfg.wall_thickness();
  std::vector<Solid> shell;
  for (const Solid& s : plan.solids) {
    if (s.kind == SolidKind::kFloor || s.kind == SolidKind::kCeiling || s.kind == SolidKind::kOuterWall) {
      shell.push_back(s);
      EXPECT_EQ(s.yaw, 0);
      // Nothing of the shell reaches into the free volume [0, fx] x [0, fy] x [0, h].
      const testing::Extent e = testing::ExtentOf(s);
      const bool inside = testing::Overlap(e.x0, e.x1, 0, fx) > 1e-6 && testing::Overlap(e.y0, e.y1, 0, fy) > 1e-6 &&
                          testing::Overlap(e.z0, e.z1, 0, h) > 1e-6;
      EXPECT_FALSE(inside);
    }
    if (s.kind == SolidKind::kFloor) {
      EXPECT_NEAR(s.center.z() + s.half.z(), 0, 1e-6);
    }
    if (s.kind == SolidKind::kCeiling) {
      EXPECT_NEAR(s.center.z() - s.half.z(), h, 1e-6);
    }
  }
  ASSERT_EQ(shell.size(), 6u);
  // Points just outside the floor, all the way round (corners included), at several heights,
  // and just below the floor and above the ceiling, are all inside some shell solid.
  auto covered = [&](const Eigen::Vector3d& p) {
    for (const Solid& s : shell) {
      if (testing::PointBoxDistance(s, p) == 0) return true;
    }
    return false;
  };
  for (int i = 0; i <= 200; ++i) {
    const double u = -t / 2 + (fx + t) * i / 200.0, v = -t / 2 + (fy + t) * i / 200.0;
    for (double z : {0.01, h / 2, h - 0.01}) {
      EXPECT_TRUE(covered({u, -t / 2, z})) << u;
      EXPECT_TRUE(covered({u, fy + t / 2, z})) << u;
      EXPECT_TRUE(covered({-t / 2, v, z})) << v;
      EXPECT_TRUE(covered({fx + t / 2, v, z})) << v;
    }
    EXPECT_TRUE(covered({u, v, -t / 2}));
    EXPECT_TRUE(covered({u, v, h + t / 2}));
  }
}

TEST(FloorPlanTest, DoorwaysFormASpanningTree) {
  const ScenarioConfig cfg = ScenarioPreset("multi-room");
  for (uint64_t seed = 0; seed < 200; ++seed) {
    Rng rng(seed);
    const FloorPlan plan = GenerateFloorPlan(cfg, rng);
    EXPECT_EQ(plan.rooms.size(), 4u);
    EXPECT_EQ(plan.doorways.size(), 3u);
    EXPECT_GE(plan.attempts, 1);
    EXPECT_LE(plan.attempts, cfg.max_iterations());
  }
}

TEST(FloorPlanTest, NoRoomForADoorThrowsAfterMaxIterations) {
  ScenarioConfig cfg = ScenarioPreset("multi-room");
  cfg.set_door_width(9.5f);  // no shared wall between 4 rooms of a 10 m floor is 9.9 m long
  cfg.set_max_iterations(20);
  Rng rng(1);
  try {
    GenerateFloorPlan(cfg, rng);
    FAIL() << "expected GenerationError";
  } catch (const GenerationError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("scenario.max_iterations = 20"), std::string::npos) << msg;
    EXPECT_NE(msg.find("scenario.door_width"), std::string::npos) << msg;
  }
}

TEST(FloorPlanTest, ManyRoomsStillConnect) {
  ScenarioConfig cfg;
  cfg.set_n_rooms(9);
  cfg.set_n_boxes(0);
  cfg.set_door_width(1.0f);
  ValidateScenario(cfg);
  for (uint64_t seed = 0; seed < 100; ++seed) {
    Rng rng(seed);
    const FloorPlan plan = GenerateFloorPlan(cfg, rng);
    EXPECT_EQ(plan.doorways.size(), 8u);
  }
}

}  // namespace
}  // namespace qs

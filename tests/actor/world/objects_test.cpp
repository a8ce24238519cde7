#include "actor/world/objects.h"

#include <gtest/gtest.h>

#include <cmath>

#include "actor/world/floor_plan.h"
#include "common/config/scenario.h"
#include "common/error.h"
#include "tests/actor/world/world_checks.h"

namespace qs {
namespace {

TEST(YawDirectionTest, MatchesLibmToTheLastBits) {
  EXPECT_EQ(YawDirection(0).x(), 1.0);
  EXPECT_EQ(YawDirection(0).y(), 0.0);
  for (int i = -2000; i <= 4000; ++i) {
    const double yaw = i * 0.0031415;  // covers [-2 pi, 4 pi] and every quadrant
    const Eigen::Vector2d d = YawDirection(yaw);
    EXPECT_NEAR(d.x(), std::cos(yaw), 4e-16) << yaw;
    EXPECT_NEAR(d.y(), std::sin(yaw), 4e-16) << yaw;
  }
}

TEST(SolidGeometryTest, FootprintAndDistanceOfAYawedBox) {
  Solid s;
  s.center = {2, 3, 0.5f};
  s.half = {1, 0.25f, 0.5f};
  s.yaw = static_cast<float>(M_PI / 2);  // long side now along y
  EXPECT_TRUE(FootprintContains(s, {2, 3.9}));
  EXPECT_TRUE(FootprintContains(s, {2.2, 2.1}));
  EXPECT_FALSE(FootprintContains(s, {2.9, 3}));
  EXPECT_FALSE(FootprintContains(s, {2, 4.1}));
  EXPECT_NEAR(DistanceToSolid(s, {2, 3, 0.5}), 0, 1e-12);
  EXPECT_NEAR(DistanceToSolid(s, {3.25, 3, 0.5}), 1.0, 1e-6);   // beyond the short side
  EXPECT_NEAR(DistanceToSolid(s, {2, 5, 0.5}), 1.0, 1e-6);      // beyond the long side
  EXPECT_NEAR(DistanceToSolid(s, {2.25 + 0.3, 4 + 0.4, 1.0 + 1.2}), 1.3, 1e-6);  // corner: (0.3, 0.4, 1.2)
  EXPECT_NEAR(FootprintRadius(s), std::sqrt(1 + 0.0625), 1e-7);
  for (int i = 0; i < 50; ++i) {  // agrees with the test's own implementation
    const Eigen::Vector3d p(0.1 * i - 1, 0.13 * i, 0.05 * i - 0.5);
    EXPECT_NEAR(DistanceToSolid(s, p), testing::PointBoxDistance(s, p), 1e-6);
  }
}

TEST(RandomLocationTest, StaysStrictlyInsideAnInteriorWithMargin) {
  const std::vector<Rect> interiors = {{0, 0, 3.95f, 10}, {4.05f, 0, 10, 10}};
  Rng rng(4);
  for (int i = 0; i < 2000; ++i) {
    const auto p = RandomLocation(interiors, 10, 10, 0.5, rng);
    ASSERT_TRUE(p.has_value());
    const bool in_a = p->x() > 0.5 && p->x() < 3.45 && p->y() > 0.5 && p->y() < 9.5;
    const bool in_b = p->x() > 4.55 && p->x() < 9.5 && p->y() > 0.5 && p->y() < 9.5;
    EXPECT_TRUE(in_a || in_b) << p->transpose();
  }
  // A margin no interior can hold: no location.
  EXPECT_FALSE(RandomLocation(interiors, 10, 10, 5.1, rng).has_value());
}

TEST(PlaceBoxesTest, TooManyBoxesThrowNamingTheField) {
  ScenarioConfig cfg = ScenarioPreset("single-room");
  cfg.set_n_boxes(120);
  cfg.set_max_iterations(3);
  ValidateScenario(cfg);
  Rng rng(2);
  const std::vector<Rect> interiors = {{0, 0, 10, 10}};
  try {
    PlaceBoxes(cfg, interiors, rng);
    FAIL() << "expected GenerationError";
  } catch (const GenerationError& e) {
    EXPECT_NE(std::string(e.what()).find("scenario.n_boxes = 120"), std::string::npos) << e.what();
  }
}

TEST(PlaceBoxesTest, CrowdedRoomRetriesLayoutsUntilAllFit) {
  // 30 boxes of up to 1.5 m in one room: a single pass sometimes leaves a box out (the thesis
  // would drop it); restarting the layout still puts all 30 in.
  ScenarioConfig cfg = ScenarioPreset("single-room");
  cfg.set_n_boxes(30);
  const std::vector<Rect> interiors = {{0, 0, 10, 10}};
  for (uint64_t seed = 0; seed < 20; ++seed) {
    Rng rng(seed);
    const auto boxes = PlaceBoxes(cfg, interiors, rng);
    ASSERT_EQ(boxes.size(), 30u);
    for (size_t i = 0; i < boxes.size(); ++i)
      for (size_t j = i + 1; j < boxes.size(); ++j) EXPECT_FALSE(testing::FootprintsOverlap(boxes[i], boxes[j]));
  }
}

TEST(PlaceStartTest, RejectsPosesInsideAnySolid) {
  // A blocker filling the whole room but a thin slab below the ceiling: the start must be above it.
  ScenarioConfig cfg = ScenarioPreset("single-room");
  cfg.set_n_boxes(0);
  Solid blocker;
  blocker.kind = SolidKind::kBlocker;
  blocker.center = {5, 5, 1.0f};
  blocker.half = {5, 5, 1.0f};  // z in [0, 2]
  const std::vector<Rect> interiors = {{0, 0, 10, 10}};
  for (uint64_t seed = 0; seed < 50; ++seed) {
    Rng rng(seed);
    const Pose p = PlaceStart(cfg, interiors, {blocker}, rng);
    EXPECT_GT(p.position.z(), 2.0 + kStartDroneRadius);
    EXPECT_LE(p.position.z(), 3.0 - cfg.start_margin() - kStartDroneRadius + 1e-6);
  }
  blocker.half.z() = 1.5f;  // z in [0, 3]: nowhere to start
  blocker.center.z() = 1.5f;
  Rng rng(1);
  EXPECT_THROW(PlaceStart(cfg, interiors, {blocker}, rng), GenerationError);
}

TEST(PlaceTargetsTest, TopBlockersLeaveTheFloorFree) {
  ScenarioConfig cfg = ScenarioPreset("single-room");
  cfg.set_n_targets(300);
  Solid top, bottom;
  top.kind = bottom.kind = SolidKind::kBlocker;
  top.center = {2.5f, 5, 2.5f};
  top.half = {2.5f, 5, 0.5f};  // left half, z in [2, 3]
  bottom.center = {7.5f, 5, 0.5f};
  bottom.half = {2.5f, 5, 0.5f};  // right half, z in [0, 1]
  Rng rng(8);
  const auto targets = PlaceTargets(cfg, {top, bottom}, rng);
  ASSERT_EQ(targets.size(), 300u);
  for (const auto& t : targets) EXPECT_LT(t.x(), 5.0f);
}

}  // namespace
}  // namespace qs

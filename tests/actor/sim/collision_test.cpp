#include "actor/sim/collision.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/random.h"
#include "tests/actor/test_world_builder.h"

namespace qs {
namespace {

using testing::EmptyRoom;
using testing::MakeSolid;

Solid RandomBox(Rng& rng) {
  return MakeSolid(SolidKind::kBox,
                   {static_cast<float>(rng.Uniform(-1, 1)), static_cast<float>(rng.Uniform(-1, 1)),
                    static_cast<float>(rng.Uniform(-1, 1))},
                   {static_cast<float>(rng.Uniform(0.05, 1)), static_cast<float>(rng.Uniform(0.05, 1)),
                    static_cast<float>(rng.Uniform(0.05, 1))},
                   static_cast<float>(rng.Uniform(0, 2 * std::numbers::pi)));
}

Eigen::Vector3d RandomPoint(Rng& rng, double r) {
  return {rng.Uniform(-r, r), rng.Uniform(-r, r), rng.Uniform(-r, r)};
}

TEST(CollisionTest, PointDistanceHandCases) {
  const Solid unit = MakeSolid(SolidKind::kBox, {0, 0, 0}, {1, 1, 1});
  EXPECT_DOUBLE_EQ(PointSolidDistanceSq({0.5, 0.2, -0.3}, unit), 0.0);       // inside
  EXPECT_NEAR(PointSolidDistanceSq({3, 0, 0}, unit), 4.0, 1e-12);            // face
  EXPECT_NEAR(PointSolidDistanceSq({2, 2, 0}, unit), 2.0, 1e-12);            // edge
  EXPECT_NEAR(PointSolidDistanceSq({2, 2, 2}, unit), 3.0, 1e-12);            // corner
  // Yawed 45 degrees: the corner now points along +x at distance sqrt(2).
  const Solid rotated = MakeSolid(SolidKind::kBox, {0, 0, 0}, {1, 1, 1}, std::numbers::pi_v<float> / 4);
  EXPECT_NEAR(std::sqrt(PointSolidDistanceSq({3, 0, 0}, rotated)), 3 - std::sqrt(2.0), 1e-6);
}

TEST(CollisionTest, SegmentDistanceHandCases) {
  const Solid unit = MakeSolid(SolidKind::kBox, {0, 0, 0}, {1, 1, 1});
  // Passes over the top face at height 1.5: distance 0.5.
  EXPECT_NEAR(SegmentSolidDistanceSq({-3, 0, 1.5}, {3, 0, 1.5}, unit), 0.25, 1e-12);
  // Passes through the box.
  EXPECT_DOUBLE_EQ(SegmentSolidDistanceSq({-3, 0.2, 0}, {3, 0.2, 0}, unit), 0.0);
  // Passes the edge (x = 1, y = 1) diagonally: closest approach to the edge line.
  EXPECT_NEAR(SegmentSolidDistanceSq({3, 0, 0}, {0, 3, 0}, unit), 0.5, 1e-12);
  // Both endpoints far but the middle near: sampling the ends alone would miss it.
  EXPECT_NEAR(SegmentSolidDistanceSq({-5, 1.1, 0}, {5, 1.1, 0}, unit), 0.01, 1e-12);
  // Degenerate segment = point.
  EXPECT_NEAR(SegmentSolidDistanceSq({2, 2, 2}, {2, 2, 2}, unit), 3.0, 1e-12);
}

TEST(CollisionTest, SegmentDistanceMatchesDenseSampling) {
  Rng rng(17);
  for (int trial = 0; trial < 3000; ++trial) {
    const Solid box = RandomBox(rng);
    const Eigen::Vector3d a = RandomPoint(rng, 3), b = RandomPoint(rng, 3);
    const double exact = std::sqrt(SegmentSolidDistanceSq(a, b, box));
    constexpr int kSamples = 4000;
    double sampled = 1e9;
    for (int i = 0; i <= kSamples; ++i) {
      const double t = static_cast<double>(i) / kSamples;
      sampled = std::min(sampled, std::sqrt(PointSolidDistanceSq(a + t * (b - a), box)));
    }
    // Exact is a lower bound of every sample and within half a sample spacing of the best one.
    const double spacing = (b - a).norm() / kSamples;
    ASSERT_LE(exact, sampled + 1e-9) << "trial " << trial;
    ASSERT_GE(exact, sampled - 0.5 * spacing - 1e-9) << "trial " << trial;
  }
}

TEST(CollisionTest, SweepAgreesWithBruteForceOnRandomPoses) {
  // The thesis-sized drone (radius 0.1) making 0.2 m moves in a cluttered room.
  World w = EmptyRoom(4, 4, 3);
  Rng rng(5);
  for (int i = 0; i < 6; ++i) {
    w.solids.push_back(MakeSolid(SolidKind::kBox,
                                 {static_cast<float>(rng.Uniform(0.5, 3.5)), static_cast<float>(rng.Uniform(0.5, 3.5)),
                                  static_cast<float>(rng.Uniform(0.2, 1.2))},
                                 {static_cast<float>(rng.Uniform(0.1, 0.6)), static_cast<float>(rng.Uniform(0.1, 0.6)),
                                  static_cast<float>(rng.Uniform(0.2, 1.2))},
                                 static_cast<float>(rng.Uniform(0, 6.28))));
  }
  const float radius = 0.1f;
  CollisionWorld cw(w, radius);
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    const Eigen::Vector3f a(rng.Uniform(-0.2, 4.2), rng.Uniform(-0.2, 4.2), rng.Uniform(-0.2, 3.2));
    const double yaw = rng.Uniform(0, 2 * std::numbers::pi);
    const int kind = static_cast<int>(rng.Below(3));
    Eigen::Vector3f b = a;
    if (kind == 0) b += 0.2f * Eigen::Vector3f(std::cos(yaw), std::sin(yaw), 0);
    if (kind == 1) b.z() += 0.2f;
    if (kind == 2) b.z() -= 0.2f;
    // Brute force: minimum clearance over 501 sphere positions along the move.
    double min_clear = 1e9;
    for (int i = 0; i <= 500; ++i) {
      const float t = i / 500.0f;
      min_clear = std::min(min_clear, cw.Clearance(a + t * (b - a)));
    }
    const bool exact = cw.SweepHits(a, b);
    if (min_clear <= radius) {
      ASSERT_TRUE(exact) << "sampled contact missed, trial " << trial;
    } else if (exact) {
      // Contact between samples: only possible within half a sample spacing of the radius.
      ASSERT_LE(min_clear, radius + 0.5 * 0.2 / 500 + 1e-6) << "trial " << trial;
    }
    (exact ? hits : misses)++;
    ASSERT_EQ(cw.SphereHits(a), cw.Clearance(a) <= radius);
  }
  EXPECT_GT(hits, 500);
  EXPECT_GT(misses, 500);
}

TEST(CollisionTest, FloorAndCeilingAreSolid) {
  World w = EmptyRoom(10, 10, 3);
  CollisionWorld cw(w, 0.1f);
  EXPECT_FALSE(cw.SphereHits({5, 5, 1.5f}));
  EXPECT_TRUE(cw.SweepHits({5, 5, 0.25f}, {5, 5, 0.05f}));   // down into the floor
  EXPECT_FALSE(cw.SweepHits({5, 5, 0.35f}, {5, 5, 0.15f}));  // stops 0.05 m clear
  EXPECT_TRUE(cw.SweepHits({5, 5, 2.8f}, {5, 5, 3.0f}));     // up into the ceiling
  EXPECT_TRUE(cw.SweepHits({9.75f, 5, 1}, {9.95f, 5, 1}));   // into the outer wall
}

}  // namespace
}  // namespace qs

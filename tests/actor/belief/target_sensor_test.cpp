#include "actor/belief/target_sensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "actor/sim/embree_scene.h"
#include "tests/actor/test_world_builder.h"

namespace qs {
namespace {

using testing::EmptyRoom;
using testing::MakeSolid;

constexpr float kPi = std::numbers::pi_v<float>;

TEST(TargetSensorTest, MaxRangeMatchesEquation31) {
  // c = 0.1 m, 168 px, 90 degrees: along-term sqrt(pz * 0.1 * 168 / 2) = sqrt(8.4 pz),
  // across-term 0.1 * 168 / 2 = 8.4 m.
  EXPECT_NEAR(MaxSensingRange(1.0f, 0.1f, 168, 168, kPi / 2, kPi / 2), std::sqrt(8.4f), 1e-5f);
  EXPECT_NEAR(MaxSensingRange(2.5f, 0.1f, 168, 168, kPi / 2, kPi / 2), std::sqrt(21.0f), 1e-5f);
  EXPECT_NEAR(MaxSensingRange(10.0f, 0.1f, 168, 168, kPi / 2, kPi / 2), 8.4f, 1e-5f);  // capped
  // Grows with altitude.
  EXPECT_LT(MaxSensingRange(0.5f, 0.1f, 168, 168, kPi / 2, kPi / 2), MaxSensingRange(1.5f, 0.1f, 168, 168, kPi / 2, kPi / 2));
}

// Reference: cast every pixel's ray onto the floor plane analytically (no depth image, no Embree)
// and collect the cells it lands in within range. In an empty room nothing occludes the floor.
std::set<int> ReferenceCells(const DepthCamera& cam, const Pose& pose, const BeliefMap& b, float dmax) {
  std::set<int> cells;
  const auto f = cam.FrameAt(pose);
  for (int v = 0; v < cam.height(); ++v) {
    for (int u = 0; u < cam.width(); ++u) {
      const Eigen::Vector3d d = f.Ray(u, v).cast<double>();
      if (d.z() >= 0) continue;
      const double t = -pose.position.z() / d.z();
      const Eigen::Vector3d p = pose.position.cast<double>() + t * d;
      if (t * d.norm() >= dmax) continue;
      const int c = b.CellAt(static_cast<float>(p.x()), static_cast<float>(p.y()));
      if (c >= 0) cells.insert(c);
    }
  }
  return cells;
}

TEST(TargetSensorTest, GroundProjectionMatchesAnalyticRays) {
  World w = EmptyRoom();
  EmbreeScene scene(w);
  DepthCamera cam{CameraConfig()};
  BeliefConfig cfg;
  BeliefMap b(w, cfg);
  TargetSensor sensor(cam, cfg);
  sensor.SetWorld(w, b);
  Rng rng(1);
  std::vector<float> depth(cam.num_pixels());
  std::vector<CellObservation> obs;
  for (const auto& [x, y, z, yaw] : std::vector<std::array<float, 4>>{
           {5, 5, 1.0f, 0.0f}, {2, 7, 2.5f, 1.2f}, {8, 3, 0.4f, 3.5f}, {5, 5, 1.7f, 5.0f}}) {
    Pose p;
    p.position = {x, y, z};
    p.yaw = yaw;
    cam.Render(scene, p, depth.data());
    sensor.Observe(depth.data(), p, b, rng, &obs);
    const float dmax = MaxSensingRange(z, 0.1f, 168, 168, kPi / 2, kPi / 2);
    const std::set<int> ref = ReferenceCells(cam, p, b, dmax);
    std::set<int> got;
    for (const auto& o : obs) {
      EXPECT_TRUE(got.insert(o.cell).second) << "cell " << o.cell << " observed twice in one step";
      EXPECT_FALSE(o.detected);  // no targets in this world
    }
    // Float (ours) against double (reference) can disagree for a pixel on a cell border or at
    // exactly d_max; allow a handful of such cells out of hundreds.
    std::vector<int> diff;
    std::set_symmetric_difference(got.begin(), got.end(), ref.begin(), ref.end(), std::back_inserter(diff));
    EXPECT_GT(ref.size(), 100u);
    EXPECT_LE(diff.size(), ref.size() / 100 + 3) << "pose " << x << "," << y << "," << z;
    // Every observed cell is within d_max horizontally (plus a cell diagonal) and in front.
    for (int c : got) {
      const float cx = (c % 100 + 0.5f) * 0.1f - x, cy = (c / 100 + 0.5f) * 0.1f - y;
      EXPECT_LE(std::hypot(cx, cy), std::sqrt(dmax * dmax - z * z) + 0.15f);
      EXPECT_GT(cx * std::cos(yaw) + cy * std::sin(yaw), 0.0f);
    }
  }
}

// The sensor only tests the columns of each row that can pass the range test. A brute-force
// loop over every pixel with the same per-pixel criteria must find exactly the same cells.
TEST(TargetSensorTest, ColumnCullingKeepsExactlyTheSamePixels) {
  World w = EmptyRoom();
  w.solids.push_back(MakeSolid(SolidKind::kBox, {3.0f, 3.0f, 0.4f}, {0.5f, 0.3f, 0.4f}, 0.4f));
  w.solids.push_back(MakeSolid(SolidKind::kBox, {7.0f, 6.0f, 1.0f}, {0.4f, 0.8f, 1.0f}, -1.1f));
  EmbreeScene scene(w);
  DepthCamera cam{CameraConfig()};
  BeliefConfig cfg;
  BeliefMap b(w, cfg);
  TargetSensor sensor(cam, cfg);
  sensor.SetWorld(w, b);
  Rng rng(9);
  std::vector<float> depth(cam.num_pixels());
  std::vector<CellObservation> obs;
  for (int trial = 0; trial < 60; ++trial) {
    Pose p;
    p.position = {static_cast<float>(rng.Uniform(0.3, 9.7)), static_cast<float>(rng.Uniform(0.3, 9.7)),
                  static_cast<float>(rng.Uniform(0.15, 2.85))};
    p.yaw = static_cast<float>(rng.Uniform(0, 2 * kPi));
    cam.Render(scene, p, depth.data());
    sensor.Observe(depth.data(), p, b, rng, &obs);
    std::set<int> got;
    for (const auto& o : obs) got.insert(o.cell);
    const auto f = cam.FrameAt(p);
    const float dmax = MaxSensingRange(p.position.z(), 0.1f, 168, 168, kPi / 2, kPi / 2);
    std::set<int> ref;
    for (int v = 0; v < 168; ++v) {
      for (int u = 0; u < 168; ++u) {
        const float xu = (u + 0.5f - f.cx) / f.fx, yv = (v + 0.5f - f.cy) / f.fy;
        const float dz = f.forward.z() - yv * f.up.z();
        const float z = depth[v * 168 + u];
        if (dz >= 0.0f || !(std::abs(p.position.z() + z * dz) <= 0.05f)) continue;
        if (z * z * (1.0f + yv * yv + xu * xu) >= dmax * dmax) continue;
        const Eigen::Vector3f row = f.forward - yv * f.up;
        const int c = b.CellAt(p.position.x() + z * (row.x() + xu * f.right.x()), p.position.y() + z * (row.y() + xu * f.right.y()));
        if (c >= 0 && b.observable(c)) ref.insert(c);
      }
    }
    EXPECT_EQ(got, ref) << "trial " << trial;
  }
}

TEST(TargetSensorTest, OccludedAndCoveredCellsAreNotSeen) {
  World w = EmptyRoom();
  // A tall box 1.5 m in front of the drone hides the floor behind it.
  w.solids.push_back(MakeSolid(SolidKind::kBox, {6.5f, 5.0f, 1.5f}, {0.3f, 1.0f, 1.5f}));
  EmbreeScene scene(w);
  DepthCamera cam{CameraConfig()};
  BeliefConfig cfg;
  BeliefMap b(w, cfg);
  TargetSensor sensor(cam, cfg);
  sensor.SetWorld(w, b);
  Rng rng(1);
  std::vector<float> depth(cam.num_pixels());
  std::vector<CellObservation> obs;
  Pose p;
  p.position = {5.0f, 5.0f, 1.0f};
  cam.Render(scene, p, depth.data());
  sensor.Observe(depth.data(), p, b, rng, &obs);
  ASSERT_FALSE(obs.empty());
  for (const auto& o : obs) {
    EXPECT_TRUE(b.observable(o.cell));
    const float cx = (o.cell % 100 + 0.5f) * 0.1f, cy = (o.cell / 100 + 0.5f) * 0.1f;
    // Behind the box (x > 6.8) within its shadow (|y - 5| < 0.5) nothing is visible.
    EXPECT_FALSE(cx > 6.85f && std::abs(cy - 5.0f) < 0.5f) << cx << "," << cy;
  }
}

TEST(TargetSensorTest, TargetsAreDetectedAndNoiseFlips) {
  World w = EmptyRoom();
  w.targets.push_back({6.55f, 5.05f});
  EmbreeScene scene(w);
  DepthCamera cam{CameraConfig()};
  BeliefConfig cfg;
  BeliefMap b(w, cfg);
  TargetSensor sensor(cam, cfg);
  sensor.SetWorld(w, b);
  const int target_cell = b.CellAt(6.55f, 5.05f);
  EXPECT_TRUE(sensor.IsTargetCell(target_cell));
  Rng rng(1);
  std::vector<float> depth(cam.num_pixels());
  std::vector<CellObservation> obs;
  Pose p;
  p.position = {5.0f, 5.0f, 1.0f};
  cam.Render(scene, p, depth.data());
  sensor.Observe(depth.data(), p, b, rng, &obs);
  int detections = 0;
  for (const auto& o : obs) {
    if (o.detected) {
      ++detections;
      EXPECT_EQ(o.cell, target_cell);
    }
  }
  EXPECT_EQ(detections, 1);
  // With a false-positive rate of 0.5, about half of the empty cells report a target.
  cfg.set_false_positive_rate(0.5f);
  TargetSensor noisy(cam, cfg);
  noisy.SetWorld(w, b);
  noisy.Observe(depth.data(), p, b, rng, &obs);
  int positives = 0;
  for (const auto& o : obs) positives += o.detected;
  EXPECT_NEAR(positives, 0.5 * obs.size(), 4 * std::sqrt(0.25 * obs.size()));
}

}  // namespace
}  // namespace qs

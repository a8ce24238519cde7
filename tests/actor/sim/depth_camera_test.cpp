#include "actor/sim/depth_camera.h"

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "common/random.h"
#include "tests/actor/test_world_builder.h"

namespace qs {
namespace {

using testing::EmptyRoom;
using testing::MakeSolid;

// Reference: ray / oriented-box intersection by the slab method in double precision, written
// independently of Embree. Returns the entry t (>= 0) or +inf; for a ray starting inside the box,
// the exit t.
double RayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Solid& s) {
  const double c = std::cos(static_cast<double>(s.yaw)), sn = std::sin(static_cast<double>(s.yaw));
  const Eigen::Vector3d q = o - s.center.cast<double>();
  const Eigen::Vector3d lo(c * q.x() + sn * q.y(), -sn * q.x() + c * q.y(), q.z());
  const Eigen::Vector3d ld(c * d.x() + sn * d.y(), -sn * d.x() + c * d.y(), d.z());
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double h = s.half[i];
    if (ld[i] == 0.0) {
      if (std::abs(lo[i]) > h) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (-h - lo[i]) / ld[i], b = (h - lo[i]) / ld[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 > t1 || t1 < 0) return std::numeric_limits<double>::infinity();
  return t0 >= 0 ? t0 : t1;
}

double ReferenceDepth(const World& w, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  for (const Solid& s : w.solids) best = std::min(best, RayBox(o, d, s));
  return best;
}

CameraConfig DefaultCamera() { return CameraConfig(); }

TEST(DepthCameraTest, FrameIsOrthonormalAndPitchedDown) {
  DepthCamera cam(DefaultCamera());
  Pose p;
  p.yaw = 0.7f;
  const auto f = cam.FrameAt(p);
  EXPECT_NEAR(f.forward.norm(), 1.0f, 1e-6f);
  EXPECT_NEAR(f.right.norm(), 1.0f, 1e-6f);
  EXPECT_NEAR(f.up.norm(), 1.0f, 1e-6f);
  EXPECT_NEAR(f.forward.dot(f.right), 0.0f, 1e-6f);
  EXPECT_NEAR(f.forward.dot(f.up), 0.0f, 1e-6f);
  EXPECT_NEAR(f.right.dot(f.up), 0.0f, 1e-6f);
  // 30 degrees below the horizon, heading along yaw.
  EXPECT_NEAR(std::asin(-f.forward.z()), 30.0 * std::numbers::pi / 180.0, 1e-6);
  EXPECT_NEAR(std::atan2(f.forward.y(), f.forward.x()), 0.7, 1e-6);
  // Right-handed: right x up = -forward  (camera looks along -z of a right-handed x-right, y-up frame)
  EXPECT_LT((f.right.cross(f.up) + f.forward).norm(), 1e-6f);
  EXPECT_NEAR(cam.vertical_fov_rad(), std::numbers::pi / 2, 1e-6);  // square image, 90 degrees
}

TEST(DepthCameraTest, CentrePixelHitsFloorAtAnalyticDistance) {
  // Camera 1.5 m above the floor pitched 30 degrees down: the optical axis meets the floor after
  // 1.5 / sin(30) = 3 m, which is also the z-depth of the (virtual) centre pixel.
  World w = EmptyRoom();
  EmbreeScene scene(w);
  CameraConfig cfg;
  cfg.set_width(8);
  cfg.set_height(8);
  DepthCamera cam(cfg);
  Pose p;
  p.position = {2.0f, 5.0f, 1.5f};
  p.yaw = 0.0f;
  std::vector<float> depth(cam.num_pixels());
  cam.Render(scene, p, depth.data());
  // Pixels (3,3),(4,3),(3,4),(4,4) straddle the axis; check each against the plane analytically.
  const auto f = cam.FrameAt(p);
  for (int v = 3; v <= 4; ++v) {
    for (int u = 3; u <= 4; ++u) {
      const Eigen::Vector3f d = f.Ray(u, v);
      const double t_floor = -1.5 / d.z();
      EXPECT_NEAR(depth[v * 8 + u], t_floor, 1e-4) << u << "," << v;
    }
  }
}

TEST(DepthCameraTest, MatchesReferenceOnRandomPosesWithBoxes) {
  World w = EmptyRoom();
  w.solids.push_back(MakeSolid(SolidKind::kBox, {3.0f, 3.0f, 0.75f}, {0.5f, 0.3f, 0.75f}, 0.4f));
  w.solids.push_back(MakeSolid(SolidKind::kBox, {7.0f, 6.0f, 1.0f}, {0.4f, 0.8f, 1.0f}, -1.1f));
  w.solids.push_back(MakeSolid(SolidKind::kWall, {5.0f, 8.0f, 1.5f}, {2.0f, 0.05f, 1.5f}));
  EmbreeScene scene(w);
  CameraConfig cfg;
  cfg.set_width(32);
  cfg.set_height(32);
  DepthCamera cam(cfg);
  std::vector<float> depth(cam.num_pixels());
  Rng rng(3);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Pose p;
    p.position = {static_cast<float>(rng.Uniform(0.3, 9.7)), static_cast<float>(rng.Uniform(0.3, 9.7)),
                  static_cast<float>(rng.Uniform(0.3, 2.7))};
    p.yaw = static_cast<float>(rng.Uniform(0, 2 * std::numbers::pi));
    cam.Render(scene, p, depth.data());
    const auto f = cam.FrameAt(p);
    for (int v = 0; v < 32; ++v) {
      for (int u = 0; u < 32; ++u) {
        const Eigen::Vector3d d = f.Ray(u, v).cast<double>();
        const double ref = ReferenceDepth(w, p.position.cast<double>(), d);
        ASSERT_TRUE(std::isfinite(ref));
        ASSERT_NEAR(depth[v * 32 + u], ref, 1e-4 * std::max(1.0, ref)) << "trial " << trial << " pixel " << u << "," << v;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 30 * 1024);
}

TEST(DepthCameraTest, RejectsBadConfig) {
  CameraConfig cfg;
  cfg.set_width(170);  // not a multiple of 4
  try {
    DepthCamera cam(cfg);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("env.camera.width"), std::string::npos);
  }
  cfg = CameraConfig();
  cfg.set_fov_deg(0.0f);
  EXPECT_THROW(DepthCamera{cfg}, std::exception);
}

}  // namespace
}  // namespace qs

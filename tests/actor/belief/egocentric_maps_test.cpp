#include "actor/belief/egocentric_maps.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "common/random.h"

#include "tests/actor/test_world_builder.h"

namespace qs {
namespace {

using testing::EmptyRoom;
constexpr float kPi = std::numbers::pi_v<float>;

// A belief with every cell certain except the block [x0, x1) x [y0, y1) (metres), still 1 bit.
BeliefMap HotBlock(const World& w, float x0, float x1, float y0, float y1) {
  BeliefConfig cfg;
  cfg.set_l_emp(-30.0f);
  BeliefMap b(w, cfg);
  std::vector<CellObservation> obs;
  for (int c = 0; c < b.num_cells(); ++c) {
    const float x = (c % b.nx() + 0.5f) * 0.1f, y = (c / b.nx() + 0.5f) * 0.1f;
    if (!(x >= x0 && x < x1 && y >= y0 && y < y1)) obs.push_back({c, false});
  }
  b.Update(obs);
  return b;
}

// Intensity-weighted centroid (u, v) of a map, in pixel-centre coordinates.
Eigen::Vector2d Centroid(const std::vector<uint8_t>& img, int s) {
  double sum = 0, su = 0, sv = 0;
  for (int v = 0; v < s; ++v) {
    for (int u = 0; u < s; ++u) {
      const double m = img[v * s + u];
      sum += m;
      su += m * u;
      sv += m * v;
    }
  }
  return {su / sum, sv / sum};
}

struct Maps {
  std::vector<uint8_t> local, global;
};

Maps RenderMaps(const BeliefMap& b, const Pose& p) {
  EgocentricMaps maps(MapConfig(), 10.0f, 10.0f, 0.1f);
  Maps m{std::vector<uint8_t>(84 * 84), std::vector<uint8_t>(84 * 84)};
  maps.Render(b, p, m.local.data(), m.global.data());
  return m;
}

TEST(EgocentricMapsTest, CellAheadAppearsAboveCentreAtAnyHeading) {
  World w = EmptyRoom();
  // Local scale: 84 px / 5 m = 16.8 px/m; centre of the map at pixel coordinate 41.5.
  // Block 1 m ahead of the drone: centroid at u = 41.5, v = 41.5 - 16.8.
  struct Case {
    float yaw, bx, by;  // heading and block centre for "1 m ahead"
  };
  for (const Case& c : {Case{0.0f, 6.0f, 5.0f}, Case{kPi / 2, 5.0f, 6.0f}, Case{kPi, 4.0f, 5.0f},
                        Case{-kPi / 2 + 2 * kPi, 5.0f, 4.0f}}) {
    BeliefMap b = HotBlock(w, c.bx - 0.2f, c.bx + 0.2f, c.by - 0.2f, c.by + 0.2f);
    Pose p;
    p.position = {5.0f, 5.0f, 1.0f};
    p.yaw = c.yaw;
    const Maps m = RenderMaps(b, p);
    const Eigen::Vector2d lc = Centroid(m.local, 84);
    EXPECT_NEAR(lc.x(), 41.5, 0.7) << "yaw " << c.yaw;
    EXPECT_NEAR(lc.y(), 41.5 - 16.8, 0.7) << "yaw " << c.yaw;
    // Global scale: 84 px / (2 * sqrt(200) m * 84 / 80) = 2.83 px/m.
    const Eigen::Vector2d gc = Centroid(m.global, 84);
    EXPECT_NEAR(gc.x(), 41.5, 0.5) << "yaw " << c.yaw;
    EXPECT_NEAR(gc.y(), 41.5 - 80.0 / (2 * std::sqrt(200.0)), 0.5) << "yaw " << c.yaw;
  }
}

TEST(EgocentricMapsTest, CellToTheRightAppearsRightOfCentre) {
  World w = EmptyRoom();
  // Facing +x, "right" is -y: a block at (5, 4) is 1 m to the right.
  BeliefMap b = HotBlock(w, 4.8f, 5.2f, 3.8f, 4.2f);
  Pose p;
  p.position = {5.0f, 5.0f, 1.0f};
  p.yaw = 0.0f;
  const Eigen::Vector2d lc = Centroid(RenderMaps(b, p).local, 84);
  EXPECT_NEAR(lc.x(), 41.5 + 16.8, 0.7);
  EXPECT_NEAR(lc.y(), 41.5, 0.7);
}

TEST(EgocentricMapsTest, OutsideTheFloorIsZeroAndGlobalAlwaysShowsTheWholeFloor) {
  World w = EmptyRoom();
  BeliefMap fresh(w, BeliefConfig());  // 1 bit everywhere on the floor
  // At the west wall facing west: everything more than 0.5 m ahead is outside the floor.
  Pose p;
  p.position = {0.5f, 5.0f, 1.0f};
  p.yaw = kPi;
  const Maps m = RenderMaps(fresh, p);
  for (int v = 0; v < 30; ++v) {
    for (int u = 0; u < 84; ++u) ASSERT_EQ(m.local[v * 84 + u], 0) << u << "," << v;
  }
  for (int v = 45; v < 84; ++v) {
    for (int u = 0; u < 84; ++u) ASSERT_EQ(m.local[v * 84 + u], 255) << u << "," << v;
  }
  // The floor is (10 m * 2.83 px/m)^2 = 800 px of the global map wherever the drone is.
  const double floor_px = std::pow(10.0 * 80.0 / (2 * std::sqrt(200.0)), 2);
  for (const auto& [x, y, yaw] : std::vector<std::array<float, 3>>{
           {0.2f, 0.2f, 0.0f}, {9.8f, 9.8f, 2.3f}, {0.2f, 9.8f, 4.0f}, {5.0f, 5.0f, 0.7f}, {9.9f, 0.1f, 5.5f}}) {
    p.position = {x, y, 1.0f};
    p.yaw = yaw;
    const Maps g = RenderMaps(fresh, p);
    double mass = 0;
    for (uint8_t q : g.global) mass += q / 255.0;
    EXPECT_NEAR(mass, floor_px, 0.03 * floor_px) << x << "," << y;
    // The floor stays inside the map with a margin, even seen from a corner of the floor.
    for (int k = 0; k < 84; ++k) {
      ASSERT_EQ(g.global[k], 0);
      ASSERT_EQ(g.global[83 * 84 + k], 0);
      ASSERT_EQ(g.global[k * 84], 0);
      ASSERT_EQ(g.global[k * 84 + 83], 0);
    }
  }
}

}  // namespace
}  // namespace qs

namespace qs {
namespace {

TEST(EgocentricMapsTest, WarpMatchesOpenCvWarpAffine) {
  // Two references: exact bilinear interpolation in double with a zero border (within rounding,
  // 1 LSB), and cv::warpAffine with INTER_LINEAR, BORDER_CONSTANT 0, WARP_INVERSE_MAP, which
  // samples at 1/32 pixel, so on a noise image with neighbour steps up to 255 it differs by up
  // to 255/64 + rounding; the comparison with it pins down the conventions (pixel centres,
  // border, direction of the map).
  Rng rng(12);
  cv::Mat src(100, 100, CV_32F);
  for (int j = 0; j < 100; ++j)
    for (int i = 0; i < 100; ++i) src.at<float>(j, i) = static_cast<float>(rng.Uniform());
  std::vector<uint8_t> ours(84 * 84);
  std::vector<float> scratch;
  for (int trial = 0; trial < 20; ++trial) {
    Pose p;
    p.position = {static_cast<float>(rng.Uniform(-1, 11)), static_cast<float>(rng.Uniform(-1, 11)), 1.0f};
    p.yaw = static_cast<float>(rng.Uniform(0, 6.28));
    const float extent = trial % 2 ? 5.0f : 30.0f;
    const cv::Matx23d m = EgocentricMaps::PixelToGrid(p, extent, 84, 10.0, 10.0);
    WarpBilinear(src.ptr<float>(), 100, 100, m, 84, 255.0f, ours.data(), &scratch);
    cv::Mat ref;
    cv::warpAffine(src, ref, m, cv::Size(84, 84), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, 0);
    auto at = [&](int i, int j) { return i >= 0 && j >= 0 && i < 100 && j < 100 ? src.at<float>(j, i) : 0.0; };
    int worst_exact = 0, worst_cv = 0;
    for (int v = 0; v < 84; ++v)
      for (int u = 0; u < 84; ++u) {
        const double x = m(0, 0) * u + m(0, 1) * v + m(0, 2), y = m(1, 0) * u + m(1, 1) * v + m(1, 2);
        const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
        const double wx = x - i, wy = y - j;
        const double exact = (1 - wy) * ((1 - wx) * at(i, j) + wx * at(i + 1, j)) + wy * ((1 - wx) * at(i, j + 1) + wx * at(i + 1, j + 1));
        const int e = static_cast<int>(std::lround(exact * 255.0));
        const int r = static_cast<int>(std::lround(std::clamp(ref.at<float>(v, u), 0.0f, 1.0f) * 255.0f));
        worst_exact = std::max(worst_exact, std::abs(e - ours[v * 84 + u]));
        worst_cv = std::max(worst_cv, std::abs(r - ours[v * 84 + u]));
      }
    EXPECT_LE(worst_exact, 1) << "trial " << trial;
    EXPECT_LE(worst_cv, 6) << "trial " << trial;
  }
}

}  // namespace
}  // namespace qs

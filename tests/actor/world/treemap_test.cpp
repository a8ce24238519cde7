#include "actor/world/treemap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "common/random.h"

namespace qs {
namespace {

void ExpectRect(const Rect& r, double x0, double y0, double x1, double y1) {
  EXPECT_NEAR(r.x0, x0, 1e-5);
  EXPECT_NEAR(r.y0, y0, 1e-5);
  EXPECT_NEAR(r.x1, x1, 1e-5);
  EXPECT_NEAR(r.y1, y1, 1e-5);
}

// Checks that `rects` tile `bounds`: every piece inside, no two sharing interior area, areas
// summing to the whole, and every edge either on the boundary or exactly (==) on another
// piece's opposite edge (the treemap promises exact shared coordinates).
void ExpectTiling(const std::vector<Rect>& rects, const Rect& bounds) {
  double sum = 0;
  for (size_t i = 0; i < rects.size(); ++i) {
    const Rect& r = rects[i];
    ASSERT_LT(r.x0, r.x1);
    ASSERT_LT(r.y0, r.y1);
    EXPECT_GE(r.x0, bounds.x0);
    EXPECT_GE(r.y0, bounds.y0);
    EXPECT_LE(r.x1, bounds.x1);
    EXPECT_LE(r.y1, bounds.y1);
    sum += double(r.Width()) * r.Depth();
    for (size_t j = i + 1; j < rects.size(); ++j) {
      const Rect& o = rects[j];
      const double ox = std::min(r.x1, o.x1) - std::max(r.x0, o.x0);
      const double oy = std::min(r.y1, o.y1) - std::max(r.y0, o.y0);
      EXPECT_FALSE(ox > 0 && oy > 0) << "pieces " << i << " and " << j << " overlap";
    }
    auto matched = [&](float edge, float boundary, auto opposite) {
      if (edge == boundary) return true;
      return std::any_of(rects.begin(), rects.end(), [&](const Rect& o) { return opposite(o) == edge; });
    };
    EXPECT_TRUE(matched(r.x0, bounds.x0, [](const Rect& o) { return o.x1; })) << "piece " << i << " x0";
    EXPECT_TRUE(matched(r.x1, bounds.x1, [](const Rect& o) { return o.x0; })) << "piece " << i << " x1";
    EXPECT_TRUE(matched(r.y0, bounds.y0, [](const Rect& o) { return o.y1; })) << "piece " << i << " y0";
    EXPECT_TRUE(matched(r.y1, bounds.y1, [](const Rect& o) { return o.y0; })) << "piece " << i << " y1";
  }
  EXPECT_NEAR(sum, double(bounds.Width()) * bounds.Depth(), 1e-5 * bounds.Area());
}

TEST(TreemapTest, PaperExampleLayout) {
  // Bruls, Huizing, van Wijk (2000), Fig. 3-4: areas 6,6,4,3,2,2,1 in a 6 x 4 rectangle.
  // Rows: {6,6} as a column on the left, {4,3} as a strip at the bottom, then {2}, {2}, {1}.
  const auto r = SquarifiedTreemap({6, 6, 4, 3, 2, 2, 1}, Rect{0, 0, 6, 4});
  ASSERT_EQ(r.size(), 7u);
  ExpectRect(r[0], 0, 0, 3, 2);
  ExpectRect(r[1], 0, 2, 3, 4);
  ExpectRect(r[2], 3, 0, 3 + 12.0 / 7, 7.0 / 3);
  ExpectRect(r[3], 3 + 12.0 / 7, 0, 6, 7.0 / 3);
  ExpectRect(r[4], 3, 7.0 / 3, 4.2, 4);
  ExpectRect(r[5], 4.2, 7.0 / 3, 5.4, 4);
  ExpectRect(r[6], 5.4, 7.0 / 3, 6, 4);
  ExpectTiling(r, Rect{0, 0, 6, 4});
}

TEST(TreemapTest, FourEqualAreasMakeAGrid) {
  const auto r = SquarifiedTreemap({1, 1, 1, 1}, Rect{0, 0, 10, 10});
  ASSERT_EQ(r.size(), 4u);
  ExpectRect(r[0], 0, 0, 5, 5);
  ExpectRect(r[1], 0, 5, 5, 10);
  ExpectRect(r[2], 5, 0, 10, 5);
  ExpectRect(r[3], 5, 5, 10, 10);
}

TEST(TreemapTest, ResultIsInInputOrderAndAreasAreScaled) {
  // Unsorted input that does not sum to the rectangle's area: pieces keep the proportions.
  const std::vector<double> areas = {1, 3, 2};
  const auto r = SquarifiedTreemap(areas, Rect{2, 1, 5, 3});  // area 6, input sums to 6
  const auto s = SquarifiedTreemap({10, 30, 20}, Rect{2, 1, 5, 3});
  ASSERT_EQ(r.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(r[i].Area(), areas[i], 1e-5);
    EXPECT_NEAR(s[i].Area(), areas[i], 1e-5);
  }
  ExpectTiling(r, Rect{2, 1, 5, 3});
}

TEST(TreemapTest, RandomAreasMatchAndTileExactly) {
  Rng rng(123);
  for (int trial = 0; trial < 500; ++trial) {
    const int n = 1 + static_cast<int>(rng.Below(24));
    const float w = static_cast<float>(rng.Uniform(1, 30)), d = static_cast<float>(rng.Uniform(1, 30));
    const Rect bounds{-3, 7, -3 + w, 7 + d};
    std::vector<double> areas(n);
    double total = 0;
    for (double& a : areas) total += (a = rng.Uniform(0.01, 10));
    const auto r = SquarifiedTreemap(areas, bounds);
    ASSERT_EQ(r.size(), areas.size());
    SCOPED_TRACE("trial " + std::to_string(trial));
    for (int i = 0; i < n; ++i) {
      const double want = areas[i] / total * double(w) * d;
      EXPECT_NEAR(double(r[i].Width()) * r[i].Depth(), want, 1e-4 * want + 1e-6);
    }
    ExpectTiling(r, bounds);
  }
}

TEST(TreemapTest, AsGivenOrderTilesExactlyAndLaysTheFirstPieceFirst) {
  Rng rng(321);
  for (int trial = 0; trial < 500; ++trial) {
    const int n = 1 + static_cast<int>(rng.Below(12));
    const float w = static_cast<float>(rng.Uniform(1, 30)), d = static_cast<float>(rng.Uniform(1, 30));
    const Rect bounds{0, 0, w, d};
    std::vector<double> areas(n);
    double total = 0;
    for (double& a : areas) total += (a = rng.Uniform(0.01, 10));
    SCOPED_TRACE("trial " + std::to_string(trial));
    const auto r = SquarifiedTreemap(areas, bounds, TreemapOrder::kAsGiven);
    ASSERT_EQ(r.size(), areas.size());
    for (int i = 0; i < n; ++i) {
      const double want = areas[i] / total * double(w) * d;
      EXPECT_NEAR(double(r[i].Width()) * r[i].Depth(), want, 1e-4 * want + 1e-6);
    }
    ExpectTiling(r, bounds);
    // The first piece given starts the first row, at the rectangle's corner.
    EXPECT_EQ(r[0].x0, bounds.x0);
    EXPECT_EQ(r[0].y0, bounds.y0);
    // Already sorted input: the two orders are the same layout, bit for bit.
    std::vector<double> sorted = areas;
    std::sort(sorted.begin(), sorted.end(), std::greater<double>());
    const auto a = SquarifiedTreemap(sorted, bounds, TreemapOrder::kAsGiven);
    const auto b = SquarifiedTreemap(sorted, bounds, TreemapOrder::kLargestFirst);
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(a[i].x0, b[i].x0);
      EXPECT_EQ(a[i].y0, b[i].y0);
      EXPECT_EQ(a[i].x1, b[i].x1);
      EXPECT_EQ(a[i].y1, b[i].y1);
    }
  }
  // Smallest first in a square: the as-given row starts with the 1, the sorted one with the 4.
  const auto small_first = SquarifiedTreemap({1, 2, 3, 4}, Rect{0, 0, 10, 10}, TreemapOrder::kAsGiven);
  const auto largest_first = SquarifiedTreemap({1, 2, 3, 4}, Rect{0, 0, 10, 10});
  EXPECT_EQ(small_first[0].x0, 0.0f);
  EXPECT_EQ(small_first[0].y0, 0.0f);
  EXPECT_EQ(largest_first[3].x0, 0.0f);
  EXPECT_EQ(largest_first[3].y0, 0.0f);
  EXPECT_FALSE(largest_first[0].x0 == 0.0f && largest_first[0].y0 == 0.0f);
}

TEST(TreemapTest, AspectRatioBoundedForRoomSizes) {
  // The floor plan's inputs: 4 sizes in [1, 2] on a square floor. Over a grid of all sorted
  // size vectors the worst piece has aspect ratio exactly 1.8, at sizes (2, 1, 1, 1): a column
  // {2, 1} 6 m wide whose smaller piece is 6 x 3.33. (100,000 uniform draws reach 1.75.) Any
  // layout that does not squarify (slice-and-dice gives 4 x 10 strips) breaks the bound.
  const int steps = 30;
  double worst = 0;
  for (int a = 0; a <= steps; ++a)
    for (int b = 0; b <= a; ++b)
      for (int c = 0; c <= b; ++c)
        for (int d = 0; d <= c; ++d) {
          // Shuffled input order: the treemap sorts internally.
          const std::vector<double> sizes = {1 + double(c) / steps, 1 + double(a) / steps, 1 + double(d) / steps,
                                             1 + double(b) / steps};
          for (const Rect& r : SquarifiedTreemap(sizes, Rect{0, 0, 10, 10})) worst = std::max(worst, AspectRatio(r));
        }
  EXPECT_LE(worst, 1.8 + 1e-5);
  EXPECT_GE(worst, 1.8 - 1e-5);  // the bound is tight: the measurement is not vacuous
}

TEST(TreemapTest, AspectRatioBoundedForRandomSizes) {
  // 16 sizes in [1, 2]: measured worst 2.18 over 100,000 draws; 2.5 is the bound we rely on.
  Rng rng(5);
  double worst = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<double> sizes(16);
    for (double& s : sizes) s = rng.Uniform(1, 2);
    for (const Rect& r : SquarifiedTreemap(sizes, Rect{0, 0, 10, 10})) worst = std::max(worst, AspectRatio(r));
  }
  EXPECT_LE(worst, 2.5);
}

TEST(TreemapTest, SinglePieceIsTheWholeRectangle) {
  const auto r = SquarifiedTreemap({0.3}, Rect{0, 0, 10, 4});
  ASSERT_EQ(r.size(), 1u);
  ExpectRect(r[0], 0, 0, 10, 4);
  EXPECT_TRUE(SquarifiedTreemap({}, Rect{0, 0, 1, 1}).empty());
}

TEST(TreemapTest, RejectsBadInput) {
  EXPECT_THROW(SquarifiedTreemap({1, 0}, Rect{0, 0, 1, 1}), std::invalid_argument);
  EXPECT_THROW(SquarifiedTreemap({1, -2}, Rect{0, 0, 1, 1}), std::invalid_argument);
  EXPECT_THROW(SquarifiedTreemap({1, std::nan("")}, Rect{0, 0, 1, 1}), std::invalid_argument);
  EXPECT_THROW(SquarifiedTreemap({1, std::numeric_limits<double>::infinity()}, Rect{0, 0, 1, 1}),
               std::invalid_argument);
  EXPECT_THROW(SquarifiedTreemap({1}, Rect{0, 0, 0, 1}), std::invalid_argument);
}

TEST(TreemapTest, AspectRatioOfRect) {
  EXPECT_DOUBLE_EQ(AspectRatio(Rect{0, 0, 2, 1}), 2.0);
  EXPECT_DOUBLE_EQ(AspectRatio(Rect{0, 0, 1, 4}), 4.0);
  EXPECT_TRUE(std::isinf(AspectRatio(Rect{0, 0, 0, 4})));
}

}  // namespace
}  // namespace qs

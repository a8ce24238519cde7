#include "actor/world/treemap.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace qs {
namespace {

// The worst aspect ratio of a row of pieces with total area `sum`, laid along a side of length
// `side`, whose largest piece is `largest` and smallest `smallest` (the paper's worst()).
double WorstRatio(double largest, double smallest, double sum, double side) {
  const double s2 = sum * sum, w2 = side * side;
  return std::max(w2 * largest / s2, s2 / (w2 * smallest));
}

}  // namespace

double AspectRatio(const Rect& r) {
  const double w = r.Width(), d = r.Depth();
  if (!(w > 0) || !(d > 0)) return std::numeric_limits<double>::infinity();
  return std::max(w / d, d / w);
}

std::vector<Rect> SquarifiedTreemap(const std::vector<double>& areas, const Rect& bounds, TreemapOrder order_by) {
  const size_t n = areas.size();
  if (n == 0) return {};
  if (!(bounds.x1 > bounds.x0) || !(bounds.y1 > bounds.y0)) {
    throw std::invalid_argument("SquarifiedTreemap: empty bounds rectangle");
  }
  for (double a : areas) {
    if (!(a > 0) || !std::isfinite(a)) throw std::invalid_argument("SquarifiedTreemap: areas must be positive and finite");
  }

  // Largest first; equal areas keep input order, so the result does not depend on std::sort.
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  if (order_by == TreemapOrder::kLargestFirst) {
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return areas[a] != areas[b] ? areas[a] > areas[b] : a < b;
    });
  }
  double x0 = bounds.x0, y0 = bounds.y0;
  const double x1 = bounds.x1, y1 = bounds.y1;
  double total = 0;
  for (double a : areas) total += a;
  const double scale = (x1 - x0) * (y1 - y0) / total;
  std::vector<double> sorted(n);
  for (size_t i = 0; i < n; ++i) sorted[i] = areas[order[i]] * scale;

  std::vector<Rect> out(n);
  size_t start = 0;
  while (start < n) {
    const bool column = (x1 - x0) >= (y1 - y0);  // row along the shorter (vertical) side
    const double side = column ? (y1 - y0) : (x1 - x0);
    // Grow the row while its worst aspect ratio does not get worse. The row's largest and
    // smallest pieces are tracked (largest first, they are its first and its last piece).
    size_t end = start + 1;
    double sum = sorted[start], largest = sorted[start], smallest = sorted[start];
    double worst = WorstRatio(largest, smallest, sum, side);
    while (end < n) {
      const double grown = sum + sorted[end];
      const double big = std::max(largest, sorted[end]), small = std::min(smallest, sorted[end]);
      const double w = WorstRatio(big, small, grown, side);
      if (w > worst) break;
      sum = grown, worst = w, largest = big, smallest = small, ++end;
    }
    // Thickness of the row; the last row takes exactly what is left.
    const double extent = column ? (x1 - x0) : (y1 - y0);
    const double thickness = end == n ? extent : std::min(sum / side, extent);
    double along = column ? y0 : x0;
    for (size_t i = start; i < end; ++i) {
      const double next = i + 1 == end ? (column ? y1 : x1) : along + sorted[i] / thickness;
      Rect& r = out[order[i]];
      if (column) {
        r = Rect{static_cast<float>(x0), static_cast<float>(along), static_cast<float>(x0 + thickness),
                 static_cast<float>(next)};
      } else {
        r = Rect{static_cast<float>(along), static_cast<float>(y0), static_cast<float>(next),
                 static_cast<float>(y0 + thickness)};
      }
      along = next;
    }
    // The free rectangle starts where the row ends: the same double as the row's far edge, so
    // both round to the same float.
    if (column) {
      x0 = end == n ? x1 : x0 + thickness;
    } else {
      y0 = end == n ? y1 : y0 + thickness;
    }
    start = end;
  }
  return out;
}

}  // namespace qs

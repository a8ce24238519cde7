// Independent geometry for the world tests: written from scratch with std::cos / std::sin so
// that the generator's own helpers (objects.h) are checked, not reused.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>

#include "actor/world/world.h"

namespace qs::testing {

inline Eigen::Vector2d Axis(const Solid& s) { return {std::cos(double(s.yaw)), std::sin(double(s.yaw))}; }

// Exact Euclidean distance from p to a yawed box (0 inside).
inline double PointBoxDistance(const Solid& s, const Eigen::Vector3d& p) {
  const Eigen::Vector2d u = Axis(s), v(-u.y(), u.x());
  const Eigen::Vector2d d(p.x() - s.center.x(), p.y() - s.center.y());
  const double lx = std::fabs(d.dot(u)) - s.half.x();
  const double ly = std::fabs(d.dot(v)) - s.half.y();
  const double lz = std::fabs(p.z() - s.center.z()) - s.half.z();
  const double ox = std::max(lx, 0.0), oy = std::max(ly, 0.0), oz = std::max(lz, 0.0);
  return std::sqrt(ox * ox + oy * oy + oz * oz);
}

// Whether p lies in the yawed footprint, boundary included, with slack `eps` (positive: larger).
inline bool PointInFootprint(const Solid& s, const Eigen::Vector2d& p, double eps = 0) {
  const Eigen::Vector2d u = Axis(s), v(-u.y(), u.x());
  const Eigen::Vector2d d(p.x() - s.center.x(), p.y() - s.center.y());
  return std::fabs(d.dot(u)) <= s.half.x() + eps && std::fabs(d.dot(v)) <= s.half.y() + eps;
}

inline std::array<Eigen::Vector2d, 4> Corners(const Solid& s) {
  const Eigen::Vector2d u = Axis(s) * double(s.half.x());
  const Eigen::Vector2d v = Eigen::Vector2d(-Axis(s).y(), Axis(s).x()) * double(s.half.y());
  const Eigen::Vector2d c(s.center.x(), s.center.y());
  return {c + u + v, c - u + v, c - u - v, c + u - v};
}

// Separating-axis test on the two footprint rectangles: true if they share interior area.
inline bool FootprintsOverlap(const Solid& a, const Solid& b) {
  const auto ca = Corners(a), cb = Corners(b);
  const Eigen::Vector2d axes[4] = {Axis(a), {-Axis(a).y(), Axis(a).x()}, Axis(b), {-Axis(b).y(), Axis(b).x()}};
  for (const Eigen::Vector2d& n : axes) {
    double a_lo = 1e30, a_hi = -1e30, b_lo = 1e30, b_hi = -1e30;
    for (const auto& p : ca) a_lo = std::min(a_lo, p.dot(n)), a_hi = std::max(a_hi, p.dot(n));
    for (const auto& p : cb) b_lo = std::min(b_lo, p.dot(n)), b_hi = std::max(b_hi, p.dot(n));
    if (a_hi <= b_lo || b_hi <= a_lo) return false;
  }
  return true;
}

// Axis-aligned extent of a yaw-0 solid.
struct Extent {
  double x0, x1, y0, y1, z0, z1;
};
inline Extent ExtentOf(const Solid& s) {
  return {double(s.center.x()) - s.half.x(), double(s.center.x()) + s.half.x(),
          double(s.center.y()) - s.half.y(), double(s.center.y()) + s.half.y(),
          double(s.center.z()) - s.half.z(), double(s.center.z()) + s.half.z()};
}

// Overlap length of [a0, a1] and [b0, b1] (negative if apart).
inline double Overlap(double a0, double a1, double b0, double b1) { return std::min(a1, b1) - std::max(a0, b0); }

// Room rectangle shrunk by half a wall on every side not on the floor's boundary.
inline Rect FreeRect(const Rect& r, float fx, float fy, float t) {
  auto in = [](float edge, float boundary) { return std::fabs(edge - boundary) < 1e-4f; };
  return Rect{in(r.x0, 0) ? r.x0 : r.x0 + t / 2, in(r.y0, 0) ? r.y0 : r.y0 + t / 2,
              in(r.x1, fx) ? r.x1 : r.x1 - t / 2, in(r.y1, fy) ? r.y1 : r.y1 - t / 2};
}

}  // namespace qs::testing

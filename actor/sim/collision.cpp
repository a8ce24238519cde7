#include "actor/sim/collision.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace qs {
namespace {

// p expressed in the solid's frame (centre at the origin, axes along the box).
Eigen::Vector3d ToLocal(const Eigen::Vector3d& p, const Solid& s) {
  const Eigen::Vector3d d = p - s.center.cast<double>();
  const double c = std::cos(static_cast<double>(s.yaw)), sn = std::sin(static_cast<double>(s.yaw));
  return {c * d.x() + sn * d.y(), -sn * d.x() + c * d.y(), d.z()};
}

// Squared distance from a point (in box frame) to the box [-h, h].
double PointBoxSq(const Eigen::Vector3d& p, const Eigen::Vector3d& h) {
  double sum = 0;
  for (int i = 0; i < 3; ++i) {
    const double e = std::max(0.0, std::abs(p[i]) - h[i]);
    sum += e * e;
  }
  return sum;
}

// Squared distance from segment a + t (b - a), t in [0, 1], to the box [-h, h] (box frame).
// f(t) = sum_i max(0, |p_i(t)| - h_i)^2 is convex and quadratic between the breakpoints where
// some p_i(t) = +-h_i; minimise the quadratic exactly on each piece.
double SegmentBoxSq(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& h) {
  const Eigen::Vector3d d = b - a;
  std::array<double, 8> ts;
  int n = 0;
  ts[n++] = 0.0;
  ts[n++] = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) continue;
    for (double bound : {-h[i], h[i]}) {
      const double t = (bound - a[i]) / d[i];
      if (t > 0.0 && t < 1.0) ts[n++] = t;
    }
  }
  for (int i = 1; i < n; ++i) {  // insertion sort: at most 8 values
    for (int j = i; j > 0 && ts[j] < ts[j - 1]; --j) std::swap(ts[j], ts[j - 1]);
  }
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k + 1 < n; ++k) {
    const double t0 = ts[k], t1 = ts[k + 1];
    const double tm = 0.5 * (t0 + t1);
    // On (t0, t1) each axis is either inside its slab (no contribution) or beyond one face:
    // contribution (p_i(t) - s h_i)^2 with s the side, a quadratic A t^2 + B t + C.
    double A = 0, B = 0;
    for (int i = 0; i < 3; ++i) {
      const double pm = a[i] + tm * d[i];
      if (std::abs(pm) <= h[i]) continue;
      const double off = a[i] - (pm > 0 ? h[i] : -h[i]);
      A += d[i] * d[i];
      B += 2.0 * d[i] * off;
    }
    double t = t0;
    if (A > 0) t = std::clamp(-B / (2.0 * A), t0, t1);
    const Eigen::Vector3d p = a + t * d;
    best = std::min({best, PointBoxSq(p, h), PointBoxSq(a + t0 * d, h), PointBoxSq(a + t1 * d, h)});
  }
  return best;
}

}  // namespace

double PointSolidDistanceSq(const Eigen::Vector3d& p, const Solid& s) {
  return PointBoxSq(ToLocal(p, s), s.half.cast<double>());
}

double SegmentSolidDistanceSq(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Solid& s) {
  return SegmentBoxSq(ToLocal(a, s), ToLocal(b, s), s.half.cast<double>());
}

CollisionWorld::CollisionWorld(const World& world, float radius) : solids_(world.solids), radius_(radius) {}

bool CollisionWorld::SphereHits(const Eigen::Vector3f& p) const {
  const Eigen::Vector3d pd = p.cast<double>();
  const double r2 = static_cast<double>(radius_) * radius_;
  for (const Solid& s : solids_) {
    if (PointSolidDistanceSq(pd, s) <= r2) return true;
  }
  return false;
}

bool CollisionWorld::SweepHits(const Eigen::Vector3f& a, const Eigen::Vector3f& b) const {
  const Eigen::Vector3d ad = a.cast<double>(), bd = b.cast<double>();
  const double r2 = static_cast<double>(radius_) * radius_;
  for (const Solid& s : solids_) {
    if (SegmentSolidDistanceSq(ad, bd, s) <= r2) return true;
  }
  return false;
}

double CollisionWorld::Clearance(const Eigen::Vector3f& p) const {
  const Eigen::Vector3d pd = p.cast<double>();
  double best = std::numeric_limits<double>::infinity();
  for (const Solid& s : solids_) best = std::min(best, PointSolidDistanceSq(pd, s));
  return std::sqrt(best);
}

}  // namespace qs

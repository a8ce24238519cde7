// Exact collision tests of the drone's sphere against the world's solids.
//
// The drone is a sphere (radius from DroneConfig, 0.2 m diameter by default). A move from a to b
// sweeps it along the segment, i.e. a capsule; the move is invalid when the capsule touches any
// solid: distance(segment, solid) <= radius. Distances are exact (closed form per interval of a
// piecewise-quadratic), not sampled. Solids are boxes yawed about z, floor and ceiling included.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "actor/world/world.h"

namespace qs {

// Squared distance from point p to the solid s (0 inside).
double PointSolidDistanceSq(const Eigen::Vector3d& p, const Solid& s);
// Squared distance from segment [a, b] to the solid s (0 if they intersect).
double SegmentSolidDistanceSq(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Solid& s);

// All solids of one world, with their inverse transforms precomputed. Immutable; thread-safe.
class CollisionWorld {
 public:
  CollisionWorld(const World& world, float radius);

  // True when the sphere at p touches a solid.
  bool SphereHits(const Eigen::Vector3f& p) const;
  // True when the sphere swept from a to b touches a solid.
  bool SweepHits(const Eigen::Vector3f& a, const Eigen::Vector3f& b) const;
  // Distance from the sphere's centre at p to the nearest solid surface (0 inside a solid).
  double Clearance(const Eigen::Vector3f& p) const;

  float radius() const { return radius_; }

 private:
  std::vector<Solid> solids_;
  float radius_;
};

}  // namespace qs

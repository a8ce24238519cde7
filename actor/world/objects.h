// Things placed into a floor plan: boxes (thesis Algorithms 2 and 3), the drone's start pose
// (Algorithm 4) and target positions on the free floor. Frame and units as in world.h.
//
// Every sampled value is rounded to float (the World's precision) before it is checked, so what
// the checks accepted is exactly what the World stores. Geometry that needs sin/cos uses
// YawDirection, a fixed polynomial, because libm's sin/cos may differ in the last bit between
// machines and a world must not.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <vector>

#include "actor/world/world.h"
#include "common/random.h"
#include "proto/env_config.pb.h"

namespace qs {

// The drone's collision radius the start pose keeps clear of (DroneConfig.radius's default,
// thesis §4.2: a 0.2 m sphere). ScenarioConfig does not carry it, and GenerateWorld takes only the
// scenario; an env configured with a larger drone must check its start pose itself.
inline constexpr float kStartDroneRadius = 0.1f;

// Tries per box (Algorithm 2), per location (Algorithm 3) and per start pose (Algorithm 4), as in
// the thesis; tries per target (ours).
inline constexpr int kBoxTries = 100;
inline constexpr int kLocationTries = 100;
inline constexpr int kStartTries = 100;
inline constexpr int kTargetTries = 1000;

// (cos yaw, sin yaw), identical on every machine (range reduction to [-pi/4, pi/4] and Taylor
// polynomials in double; within 2e-16 of the true values for |yaw| <= 8 pi).
Eigen::Vector2d YawDirection(double yaw);

// Whether p (x, y) lies in the solid's yawed footprint rectangle, boundary included.
bool FootprintContains(const Solid& s, const Eigen::Vector2d& p);

// Euclidean distance from p to the solid (a yawed box); 0 when p is inside or on it.
double DistanceToSolid(const Solid& s, const Eigen::Vector3d& p);

// The bounding-circle radius of a box's footprint: half its diagonal (Algorithm 2).
double FootprintRadius(const Solid& s);

// Algorithm 3, get_random_location(margin): a point uniform over the floor, accepted when it lies
// strictly inside some room interior shrunk by margin; nullopt after kLocationTries misses.
std::optional<Eigen::Vector2f> RandomLocation(const std::vector<Rect>& interiors, float floor_x, float floor_y,
                                              double margin, Rng& rng);

// Algorithm 2: scenario.n_boxes kBox solids standing on the floor, footprint sides uniform in
// [box_size_min, box_size_max], height uniform in [box_height_min, box_height_max], centre from
// RandomLocation(radius + box_wall_margin), bounding circles strictly apart, yaw uniform in
// [0, 2 pi). kBoxTries per box as in the thesis; where the thesis would then silently leave the
// box out, we start the whole layout again (up to scenario.max_iterations layouts), so a world
// always holds exactly n_boxes boxes. GenerationError naming scenario.n_boxes if no layout fits.
std::vector<Solid> PlaceBoxes(const ScenarioConfig& cfg, const std::vector<Rect>& interiors, Rng& rng);

// Algorithm 4 with margin m = start_margin + kStartDroneRadius: xy from RandomLocation(m), clear of
// every box's bounding circle by m, z uniform in [m, height - m], and (a check the thesis does
// not need with its geometry, kept so that no future layout can break it) farther than
// kStartDroneRadius from every solid, blockers included. Yaw uniform in [0, 2 pi).
// GenerationError after kStartTries.
Pose PlaceStart(const ScenarioConfig& cfg, const std::vector<Rect>& interiors, const std::vector<Solid>& solids,
                Rng& rng);

// scenario.n_targets points uniform over the free floor: not inside (boundary included) the
// footprint of any solid standing on the floor (walls, bottom blockers, boxes). A top blocker
// leaves the floor under it free. GenerationError after kTargetTries misses for one target.
std::vector<Eigen::Vector2f> PlaceTargets(const ScenarioConfig& cfg, const std::vector<Solid>& solids, Rng& rng);

}  // namespace qs

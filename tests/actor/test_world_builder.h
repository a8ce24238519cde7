// Hand-built worlds for the sim and belief tests, independent of the world generator.
#pragma once

#include "actor/world/world.h"

namespace qs::testing {

inline Solid MakeSolid(SolidKind kind, Eigen::Vector3f center, Eigen::Vector3f half, float yaw = 0.0f) {
  Solid s;
  s.kind = kind;
  s.center = center;
  s.half = half;
  s.yaw = yaw;
  return s;
}

// A closed empty room [0, sx] x [0, sy] x [0, h] with 0.1 m slabs outside it.
inline World EmptyRoom(float sx = 10.0f, float sy = 10.0f, float h = 3.0f) {
  World w;
  w.scenario = "test";
  w.size_x = sx;
  w.size_y = sy;
  w.height = h;
  w.rooms.push_back(Rect{0, 0, sx, sy});
  const float t = 0.1f;
  w.solids.push_back(MakeSolid(SolidKind::kFloor, {sx / 2, sy / 2, -t / 2}, {sx / 2 + t, sy / 2 + t, t / 2}));
  w.solids.push_back(MakeSolid(SolidKind::kCeiling, {sx / 2, sy / 2, h + t / 2}, {sx / 2 + t, sy / 2 + t, t / 2}));
  w.solids.push_back(MakeSolid(SolidKind::kOuterWall, {-t / 2, sy / 2, h / 2}, {t / 2, sy / 2 + t, h / 2}));
  w.solids.push_back(MakeSolid(SolidKind::kOuterWall, {sx + t / 2, sy / 2, h / 2}, {t / 2, sy / 2 + t, h / 2}));
  w.solids.push_back(MakeSolid(SolidKind::kOuterWall, {sx / 2, -t / 2, h / 2}, {sx / 2 + t, t / 2, h / 2}));
  w.solids.push_back(MakeSolid(SolidKind::kOuterWall, {sx / 2, sy + t / 2, h / 2}, {sx / 2 + t, t / 2, h / 2}));
  w.start.position = {sx / 2, sy / 2, h / 2};
  return w;
}

}  // namespace qs::testing

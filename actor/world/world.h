// A generated indoor world: floor plan, walls, doorway blockers, boxes, targets and start pose.
//
// Frame: x east, y north, z up, metres. The floor is [0, size_x] x [0, size_y] at z = 0, the
// ceiling at z = height. Yaw is measured from +x towards +y (counter-clockwise seen from above).
// Every solid thing, floor and ceiling included, is a Solid (a box yawed about z), so rendering
// and collision treat them all alike. Outer walls and the floor/ceiling slabs lie outside the
// free volume, so the free floor is exactly size_x x size_y.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace qs {

struct Rect {  // axis-aligned footprint, x0 < x1, y0 < y1
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  float Width() const { return x1 - x0; }
  float Depth() const { return y1 - y0; }
  float Area() const { return Width() * Depth(); }
};

enum class SolidKind : uint8_t { kFloor, kCeiling, kOuterWall, kWall, kBlocker, kBox };

struct Solid {
  SolidKind kind = SolidKind::kBox;
  Eigen::Vector3f center = Eigen::Vector3f::Zero();
  Eigen::Vector3f half = Eigen::Vector3f::Zero();  // half extents in the solid's own frame
  float yaw = 0;                                   // rotation about z, radians
};

// An opening in the wall between two rooms, spanning the full height unless blocked.
struct Doorway {
  int room_a = -1, room_b = -1;
  Eigen::Vector2f from = Eigen::Vector2f::Zero();  // the opening's ends on the wall's centre line
  Eigen::Vector2f to = Eigen::Vector2f::Zero();
  enum class Blocker : uint8_t { kNone, kBottom, kTop } blocker = Blocker::kNone;
};

struct Pose {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  float yaw = 0;
};

struct World {
  std::string scenario;  // preset name or "custom"
  uint64_t seed = 0;
  float size_x = 0, size_y = 0, height = 0;
  std::vector<Rect> rooms;
  std::vector<Solid> solids;  // floor, ceiling, outer walls, inner walls, blockers, boxes
  std::vector<Doorway> doorways;
  std::vector<Eigen::Vector2f> targets;  // target positions on the floor
  Pose start;
};

}  // namespace qs

// Floor plan generator, thesis Algorithm 1 (§4.3): rooms from a squarified treemap, walls
// between adjacent rooms, doorways until every room is reachable, outer shell, and the
// varying-doorway blockers.
//
// Frame and units as in world.h. The free floor is exactly [0, floor_x] x [0, floor_y]: outer
// walls, floor and ceiling slabs lie outside it. Interior walls are wall_thickness thick, centred
// on the shared room edge, full height, and split around each doorway. Doorways are full-height
// openings door_width wide; a varying-doorway blocker closes the bottom or top
// blocker_fraction x height of one.
#pragma once

#include <vector>

#include "actor/world/world.h"
#include "common/random.h"
#include "proto/env_config.pb.h"

namespace qs {

// The stretch of edge two rooms have in common, found with a tolerance (treemap coordinates are
// floats; two edges closer than `tolerance` are the same line).
struct SharedWall {
  int room_a = -1, room_b = -1;  // room_a on the low side (left of a vertical wall, below a horizontal one)
  bool vertical = false;         // true: the wall runs along y on the line x = line
  float line = 0;                // centre-line coordinate (mean of the two room edges)
  float lo = 0, hi = 0;          // extent along the wall, lo < hi
  float Length() const { return hi - lo; }
};

// Every pair of rooms whose edges lie on a common line (within tolerance) and overlap by more
// than tolerance along it, one entry per such pair (two rectangles of a tiling share at most one
// edge stretch), in order of (lower room index, higher room index).
std::vector<SharedWall> FindSharedWalls(const std::vector<Rect>& rooms, float tolerance);

// Room i's free floor: rooms[i] shrunk by half the wall thickness on each side that has an
// interior wall (sides on the outer boundary, within tolerance, are not shrunk: outer walls lie
// outside the floor).
std::vector<Rect> RoomInteriors(const std::vector<Rect>& rooms, float floor_x, float floor_y, float wall_thickness,
                                float tolerance);

struct FloorPlan {
  std::vector<Rect> rooms;          // tile [0, floor_x] x [0, floor_y]
  std::vector<SharedWall> walls;    // every shared wall, with or without a doorway
  std::vector<Doorway> doorways;    // a spanning tree of the rooms graph: n_rooms - 1 doorways
  std::vector<Solid> solids;        // floor, ceiling, 4 outer walls, interior wall pieces, blockers
  int attempts = 0;                 // room-size draws used (1 .. max_iterations)
};

// Algorithm 1 for a resolved, validated scenario (ResolveScenario). Draws only from rng.
// Each attempt draws n_rooms sizes uniform in [1, size_ratio], tiles the floor with them and
// links rooms through walls long enough for a doorway (door_width plus an end clearance of
// max(door_end_margin, wall_thickness / 2) at each end) in a random order, union-find style,
// until all rooms are connected. Throws GenerationError (without scenario or seed: the caller
// adds them) when no attempt out of max_iterations connects every room.
FloorPlan GenerateFloorPlan(const ScenarioConfig& cfg, Rng& rng);

}  // namespace qs

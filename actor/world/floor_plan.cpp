#include "actor/world/floor_plan.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <utility>

#include "actor/world/treemap.h"
#include "common/error.h"

namespace qs {
namespace {

// Minimal union-find over room indices (path halving; sizes are tiny).
class Components {
 public:
  explicit Components(int n) : parent_(n), count_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int Find(int i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  bool Join(int a, int b) {  // false if already connected
    a = Find(a), b = Find(b);
    if (a == b) return false;
    parent_[b] = a;
    --count_;
    return true;
  }
  int Count() const { return count_; }  // number of components

 private:
  std::vector<int> parent_;
  int count_;
};

// Box solid from an axis-aligned extent (yaw 0).
Solid AxisBox(SolidKind kind, double x0, double x1, double y0, double y1, double z0, double z1) {
  Solid s;
  s.kind = kind;
  s.center = Eigen::Vector3f(static_cast<float>((x0 + x1) / 2), static_cast<float>((y0 + y1) / 2),
                             static_cast<float>((z0 + z1) / 2));
  s.half = Eigen::Vector3f(static_cast<float>((x1 - x0) / 2), static_cast<float>((y1 - y0) / 2),
                           static_cast<float>((z1 - z0) / 2));
  s.yaw = 0;
  return s;
}

// A wall-aligned box over [lo, hi] along `wall`, wall_thickness across it, [z0, z1] high.
Solid WallBox(SolidKind kind, const SharedWall& wall, double lo, double hi, double t, double z0, double z1) {
  const double c = wall.line;
  return wall.vertical ? AxisBox(kind, c - t / 2, c + t / 2, lo, hi, z0, z1)
                       : AxisBox(kind, lo, hi, c - t / 2, c + t / 2, z0, z1);
}

// Floor and ceiling slabs and the four outer walls, all outside the free volume. The slabs and
// the walls on x = 0 and x = floor_x reach over the corners, so the shell is closed.
void AddShell(const ScenarioConfig& cfg, std::vector<Solid>& out) {
  const double fx = cfg.floor_x(), fy = cfg.floor_y(), h = cfg.height(), t = cfg.wall_thickness();
  out.push_back(AxisBox(SolidKind::kFloor, -t, fx + t, -t, fy + t, -t, 0));
  out.push_back(AxisBox(SolidKind::kCeiling, -t, fx + t, -t, fy + t, h, h + t));
  out.push_back(AxisBox(SolidKind::kOuterWall, -t, 0, -t, fy + t, 0, h));
  out.push_back(AxisBox(SolidKind::kOuterWall, fx, fx + t, -t, fy + t, 0, h));
  out.push_back(AxisBox(SolidKind::kOuterWall, 0, fx, -t, 0, 0, h));
  out.push_back(AxisBox(SolidKind::kOuterWall, 0, fx, fy, fy + t, 0, h));
}

// Clearance a doorway keeps from each end of its wall. At least half a wall thickness, so that
// the opening never cuts into a wall that meets this one at a T-junction.
double DoorEndClearance(const ScenarioConfig& cfg) {
  return std::max<double>(cfg.door_end_margin(), cfg.wall_thickness() / 2.0);
}

}  // namespace

std::vector<SharedWall> FindSharedWalls(const std::vector<Rect>& rooms, float tolerance) {
  std::vector<SharedWall> walls;
  const int n = static_cast<int>(rooms.size());
  auto near = [&](float a, float b) { return std::fabs(a - b) <= tolerance; };
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const Rect& a = rooms[i];
      const Rect& b = rooms[j];
      // Vertical wall: one room's right edge on the other's left edge.
      for (int flip = 0; flip < 2; ++flip) {
        const Rect& lo_room = flip ? b : a;  // candidate left (or lower) room
        const Rect& hi_room = flip ? a : b;
        const int lo_idx = flip ? j : i, hi_idx = flip ? i : j;
        if (near(lo_room.x1, hi_room.x0)) {
          const float lo = std::max(lo_room.y0, hi_room.y0), hi = std::min(lo_room.y1, hi_room.y1);
          if (hi - lo > tolerance) {
            walls.push_back({lo_idx, hi_idx, true, (lo_room.x1 + hi_room.x0) / 2, lo, hi});
          }
        }
        if (near(lo_room.y1, hi_room.y0)) {
          const float lo = std::max(lo_room.x0, hi_room.x0), hi = std::min(lo_room.x1, hi_room.x1);
          if (hi - lo > tolerance) {
            walls.push_back({lo_idx, hi_idx, false, (lo_room.y1 + hi_room.y0) / 2, lo, hi});
          }
        }
      }
    }
  }
  return walls;
}

std::vector<Rect> RoomInteriors(const std::vector<Rect>& rooms, float floor_x, float floor_y, float wall_thickness,
                                float tolerance) {
  std::vector<Rect> out;
  out.reserve(rooms.size());
  const double half = wall_thickness / 2.0;
  auto shrink = [&](double edge, double boundary, double inward) {
    return std::fabs(edge - boundary) <= tolerance ? edge : edge + inward;
  };
  for (const Rect& r : rooms) {
    out.push_back(Rect{static_cast<float>(shrink(r.x0, 0, half)), static_cast<float>(shrink(r.y0, 0, half)),
                       static_cast<float>(shrink(r.x1, floor_x, -half)),
                       static_cast<float>(shrink(r.y1, floor_y, -half))});
  }
  return out;
}

FloorPlan GenerateFloorPlan(const ScenarioConfig& cfg, Rng& rng) {
  const int n = cfg.n_rooms();
  const Rect floor{0, 0, cfg.floor_x(), cfg.floor_y()};
  const double door = cfg.door_width();
  const double clearance = DoorEndClearance(cfg);
  const double needed = door + 2 * clearance;

  FloorPlan plan;
  std::vector<int> linked;  // indices into plan.walls, in the order they were linked
  bool connected = false;
  for (int attempt = 1; attempt <= cfg.max_iterations() && !connected; ++attempt) {
    plan.attempts = attempt;
    std::vector<double> sizes(n);
    for (double& s : sizes) s = rng.Uniform(1.0, cfg.size_ratio());
    plan.rooms = SquarifiedTreemap(sizes, floor,  // normalises the sizes to the floor area
                                   cfg.treemap_sorted() ? TreemapOrder::kLargestFirst : TreemapOrder::kAsGiven);
    plan.walls = FindSharedWalls(plan.rooms, cfg.wall_tolerance());

    // link_rooms: walls that can hold a doorway, in random order (Fisher-Yates on our Rng, not
    // std::shuffle, whose algorithm is implementation-defined); a wall gets a doorway when it
    // joins two rooms that are not yet connected, so the doorways form a spanning tree.
    std::vector<int> candidates;
    for (int w = 0; w < static_cast<int>(plan.walls.size()); ++w) {
      if (plan.walls[w].Length() >= needed) candidates.push_back(w);
    }
    for (size_t k = candidates.size(); k > 1; --k) {
      std::swap(candidates[k - 1], candidates[rng.Below(k)]);
    }
    Components rooms_graph(n);
    linked.clear();
    for (int w : candidates) {
      if (rooms_graph.Count() == 1) break;
      if (rooms_graph.Join(plan.walls[w].room_a, plan.walls[w].room_b)) linked.push_back(w);
    }
    connected = rooms_graph.Count() == 1;
  }
  if (!connected) {
    std::ostringstream os;
    os << "no floor plan with every room reachable after scenario.max_iterations = " << cfg.max_iterations()
       << " attempts (scenario.n_rooms = " << n << ", scenario.door_width = " << cfg.door_width()
       << " plus " << clearance << " m at each end of a wall)";
    throw GenerationError(os.str());
  }

  // add_doorways: a random position along each linked wall, then the wall pieces around it.
  std::vector<int> door_of_wall(plan.walls.size(), -1);
  for (int w : linked) {
    const SharedWall& wall = plan.walls[w];
    const double centre = rng.Uniform(wall.lo + clearance + door / 2, wall.hi - clearance - door / 2);
    const float from = static_cast<float>(centre - door / 2), to = static_cast<float>(centre + door / 2);
    Doorway d;
    d.room_a = wall.room_a, d.room_b = wall.room_b;
    d.from = wall.vertical ? Eigen::Vector2f(wall.line, from) : Eigen::Vector2f(from, wall.line);
    d.to = wall.vertical ? Eigen::Vector2f(wall.line, to) : Eigen::Vector2f(to, wall.line);
    door_of_wall[w] = static_cast<int>(plan.doorways.size());
    plan.doorways.push_back(d);
  }

  const double h = cfg.height(), t = cfg.wall_thickness();
  AddShell(cfg, plan.solids);
  for (size_t w = 0; w < plan.walls.size(); ++w) {
    const SharedWall& wall = plan.walls[w];
    if (door_of_wall[w] < 0) {
      plan.solids.push_back(WallBox(SolidKind::kWall, wall, wall.lo, wall.hi, t, 0, h));
      continue;
    }
    const Doorway& d = plan.doorways[door_of_wall[w]];
    const float from = wall.vertical ? d.from.y() : d.from.x(), to = wall.vertical ? d.to.y() : d.to.x();
    plan.solids.push_back(WallBox(SolidKind::kWall, wall, wall.lo, from, t, 0, h));
    plan.solids.push_back(WallBox(SolidKind::kWall, wall, to, wall.hi, t, 0, h));
  }

  // Varying doorway heights: each doorway is blocked at the bottom or the top, at random.
  if (cfg.varying_doorways()) {
    const double blocked = cfg.blocker_fraction() * h;
    for (int w : linked) {
      Doorway& d = plan.doorways[door_of_wall[w]];
      const SharedWall& wall = plan.walls[w];
      const bool bottom = rng.Bernoulli(0.5);
      d.blocker = bottom ? Doorway::Blocker::kBottom : Doorway::Blocker::kTop;
      const float from = wall.vertical ? d.from.y() : d.from.x(), to = wall.vertical ? d.to.y() : d.to.x();
      plan.solids.push_back(bottom ? WallBox(SolidKind::kBlocker, wall, from, to, t, 0, blocked)
                                   : WallBox(SolidKind::kBlocker, wall, from, to, t, h - blocked, h));
    }
  }
  return plan;
}

}  // namespace qs

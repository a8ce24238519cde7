#include "actor/world/generate_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <queue>
#include <set>

#include "actor/world/objects.h"
#include "common/config/scenario.h"
#include "actor/world/treemap.h"
#include "common/error.h"
#include "tests/actor/world/world_checks.h"

namespace qs {
namespace {

constexpr double kEps = 1e-4;  // metres: slack for float-stored geometry
constexpr double kTwoPi = 2 * M_PI;

ScenarioConfig Preset(const std::string& name) {
  ScenarioConfig cfg;
  cfg.set_preset(name);
  return cfg;
}

std::vector<const Solid*> OfKind(const World& w, SolidKind kind) {
  std::vector<const Solid*> out;
  for (const Solid& s : w.solids) {
    if (s.kind == kind) out.push_back(&s);
  }
  return out;
}

// ---- the properties every generated world must have -------------------------------------

void CheckRoomsTileTheFloor(const World& w) {
  double area = 0;
  for (size_t i = 0; i < w.rooms.size(); ++i) {
    const Rect& r = w.rooms[i];
    EXPECT_GE(r.x0, 0);
    EXPECT_GE(r.y0, 0);
    EXPECT_LE(r.x1, w.size_x);
    EXPECT_LE(r.y1, w.size_y);
    area += double(r.Width()) * r.Depth();
    for (size_t j = i + 1; j < w.rooms.size(); ++j) {
      const Rect& o = w.rooms[j];
      EXPECT_FALSE(testing::Overlap(r.x0, r.x1, o.x0, o.x1) > kEps && testing::Overlap(r.y0, r.y1, o.y0, o.y1) > kEps)
          << "rooms " << i << " and " << j << " overlap";
    }
  }
  EXPECT_NEAR(area, double(w.size_x) * w.size_y, 1e-5 * w.size_x * w.size_y);
}

// The common edge of rooms a and b, computed here from scratch: (vertical, line, lo, hi), or
// nothing if they are not neighbours.
struct Edge {
  bool vertical;
  double line, lo, hi;
};
std::optional<Edge> CommonEdge(const Rect& a, const Rect& b) {
  auto same = [](double u, double v) { return std::fabs(u - v) < 1e-3; };
  if (same(a.x1, b.x0) || same(b.x1, a.x0)) {
    const double line = same(a.x1, b.x0) ? a.x1 : a.x0;
    const double lo = std::max(a.y0, b.y0), hi = std::min(a.y1, b.y1);
    if (hi - lo > 1e-3) return Edge{true, line, lo, hi};
  }
  if (same(a.y1, b.y0) || same(b.y1, a.y0)) {
    const double line = same(a.y1, b.y0) ? a.y1 : a.y0;
    const double lo = std::max(a.x0, b.x0), hi = std::min(a.x1, b.x1);
    if (hi - lo > 1e-3) return Edge{false, line, lo, hi};
  }
  return std::nullopt;
}

void CheckEveryRoomReachable(const World& w) {
  const int n = static_cast<int>(w.rooms.size());
  std::vector<std::vector<int>> next(n);
  for (const Doorway& d : w.doorways) {
    ASSERT_GE(d.room_a, 0);
    ASSERT_LT(d.room_a, n);
    ASSERT_GE(d.room_b, 0);
    ASSERT_LT(d.room_b, n);
    next[d.room_a].push_back(d.room_b);
    next[d.room_b].push_back(d.room_a);
  }
  std::vector<bool> seen(n, false);
  std::queue<int> todo;
  todo.push(0);
  seen[0] = true;
  int reached = 1;
  while (!todo.empty()) {
    const int r = todo.front();
    todo.pop();
    for (int o : next[r]) {
      if (!seen[o]) seen[o] = true, ++reached, todo.push(o);
    }
  }
  EXPECT_EQ(reached, n);
}

void CheckDoorways(const World& w, const ScenarioConfig& cfg) {
  const double t = cfg.wall_thickness(), h = w.height, door = cfg.door_width();
  const double end_margin = std::max<double>(cfg.door_end_margin(), t / 2);
  const auto blockers = OfKind(w, SolidKind::kBlocker);
  EXPECT_EQ(blockers.size(), cfg.varying_doorways() ? w.doorways.size() : 0u);
  for (const Doorway& d : w.doorways) {
    const auto edge = CommonEdge(w.rooms[d.room_a], w.rooms[d.room_b]);
    ASSERT_TRUE(edge.has_value()) << "doorway between rooms that share no wall";
    // On the shared wall's line, door_width wide, within the wall with the end margin.
    const Eigen::Vector2d from = d.from.cast<double>(), to = d.to.cast<double>();
    const double across_from = edge->vertical ? from.x() : from.y(), across_to = edge->vertical ? to.x() : to.y();
    const double lo = edge->vertical ? from.y() : from.x(), hi = edge->vertical ? to.y() : to.x();
    EXPECT_NEAR(across_from, edge->line, 1e-3);
    EXPECT_NEAR(across_to, edge->line, 1e-3);
    EXPECT_NEAR(hi - lo, door, kEps);
    EXPECT_GE(lo, edge->lo + end_margin - kEps);
    EXPECT_LE(hi, edge->hi - end_margin + kEps);

    // The opening: nothing of a wall in it.
    const testing::Extent opening = edge->vertical ? testing::Extent{edge->line - t / 2, edge->line + t / 2, lo, hi, 0, h}
                                                : testing::Extent{lo, hi, edge->line - t / 2, edge->line + t / 2, 0, h};
    auto overlaps = [&](const Solid& s) {
      const testing::Extent e = testing::ExtentOf(s);
      return testing::Overlap(e.x0, e.x1, opening.x0, opening.x1) > kEps &&
             testing::Overlap(e.y0, e.y1, opening.y0, opening.y1) > kEps &&
             testing::Overlap(e.z0, e.z1, opening.z0, opening.z1) > kEps;
    };
    for (const Solid& s : w.solids) {
      if (s.kind == SolidKind::kWall || s.kind == SolidKind::kOuterWall) {
        ASSERT_EQ(s.yaw, 0);
        EXPECT_FALSE(overlaps(s)) << "a wall overlaps the doorway opening";
      }
    }

    // Varying doorways: exactly one blocker in the opening, of the right size, where recorded.
    int in_opening = 0;
    for (const Solid* b : blockers) {
      if (!overlaps(*b)) continue;
      ++in_opening;
      const testing::Extent e = testing::ExtentOf(*b);
      EXPECT_NEAR(e.z1 - e.z0, cfg.blocker_fraction() * h, kEps);
      EXPECT_NEAR(edge->vertical ? e.y1 - e.y0 : e.x1 - e.x0, door, kEps);
      EXPECT_NEAR(edge->vertical ? e.x1 - e.x0 : e.y1 - e.y0, t, kEps);
      if (d.blocker == Doorway::Blocker::kBottom) {
        EXPECT_NEAR(e.z0, 0, kEps);
      } else {
        EXPECT_EQ(d.blocker, Doorway::Blocker::kTop);
        EXPECT_NEAR(e.z1, h, kEps);
      }
    }
    if (cfg.varying_doorways()) {
      EXPECT_NE(d.blocker, Doorway::Blocker::kNone);
      EXPECT_EQ(in_opening, 1);
    } else {
      EXPECT_EQ(d.blocker, Doorway::Blocker::kNone);
    }
  }
}

// Walls really separate rooms: every point of a shared edge's centre line is inside a wall
// solid, or in a doorway between those two rooms.
void CheckWallsCoverSharedEdges(const World& w) {
  const auto walls = OfKind(w, SolidKind::kWall);
  size_t shared_edges = 0;
  for (size_t a = 0; a < w.rooms.size(); ++a) {
    for (size_t b = a + 1; b < w.rooms.size(); ++b) {
      const auto edge = CommonEdge(w.rooms[a], w.rooms[b]);
      if (!edge) continue;
      ++shared_edges;
      for (int k = 0; k <= 100; ++k) {
        const double u = edge->lo + (edge->hi - edge->lo) * k / 100.0;
        const Eigen::Vector2d p = edge->vertical ? Eigen::Vector2d(edge->line, u) : Eigen::Vector2d(u, edge->line);
        bool in_door = false;
        for (const Doorway& d : w.doorways) {
          if (!((d.room_a == int(a) && d.room_b == int(b)) || (d.room_a == int(b) && d.room_b == int(a)))) continue;
          const double lo = edge->vertical ? d.from.y() : d.from.x(), hi = edge->vertical ? d.to.y() : d.to.x();
          in_door |= u >= lo - kEps && u <= hi + kEps;
        }
        bool in_wall = false;
        for (const Solid* s : walls) in_wall |= testing::PointInFootprint(*s, p, 1e-6);
        EXPECT_TRUE(in_door || in_wall) << "gap in the wall between rooms " << a << " and " << b << " at "
                                        << p.transpose();
      }
    }
  }
  // No wall is anywhere but on a shared edge (single room: none at all).
  if (shared_edges == 0) {
    EXPECT_TRUE(walls.empty());
  }
  for (const Solid* s : walls) EXPECT_NEAR(s->half.z() * 2, w.height, kEps);
}

void CheckBoxes(const World& w, const ScenarioConfig& cfg) {
  const auto boxes = OfKind(w, SolidKind::kBox);
  ASSERT_EQ(int(boxes.size()), cfg.n_boxes());
  const double margin = cfg.box_wall_margin();
  for (size_t i = 0; i < boxes.size(); ++i) {
    const Solid& b = *boxes[i];
    EXPECT_NEAR(b.center.z() - b.half.z(), 0, 1e-6);  // on the floor
    EXPECT_GE(2 * b.half.x(), cfg.box_size_min() - 1e-6);
    EXPECT_LE(2 * b.half.x(), cfg.box_size_max() + 1e-6);
    EXPECT_GE(2 * b.half.y(), cfg.box_size_min() - 1e-6);
    EXPECT_LE(2 * b.half.y(), cfg.box_size_max() + 1e-6);
    EXPECT_GE(2 * b.half.z(), cfg.box_height_min() - 1e-6);
    EXPECT_LE(2 * b.half.z(), cfg.box_height_max() + 1e-6);
    EXPECT_GE(b.yaw, 0);
    EXPECT_LT(b.yaw, kTwoPi);
    // The bounding circle, plus the wall margin, inside one room's free rectangle.
    const double r = std::hypot(double(b.half.x()), double(b.half.y()));
    bool in_room = false;
    for (const Rect& room : w.rooms) {
      const Rect f = testing::FreeRect(room, w.size_x, w.size_y, cfg.wall_thickness());
      in_room |= b.center.x() - r - margin >= f.x0 - kEps && b.center.x() + r + margin <= f.x1 + kEps &&
                 b.center.y() - r - margin >= f.y0 - kEps && b.center.y() + r + margin <= f.y1 + kEps;
    }
    EXPECT_TRUE(in_room) << "box " << i << " not inside a room with its margin";
    // No overlap with anything else standing in the world: other boxes (radius test and exact
    // rectangles) and walls.
    for (size_t j = i + 1; j < boxes.size(); ++j) {
      const Solid& o = *boxes[j];
      const double dist = (b.center.head<2>() - o.center.head<2>()).cast<double>().norm();
      EXPECT_GT(dist, r + std::hypot(double(o.half.x()), double(o.half.y())));
      EXPECT_FALSE(testing::FootprintsOverlap(b, o));
    }
    for (const Solid& s : w.solids) {
      if (s.kind == SolidKind::kWall || s.kind == SolidKind::kOuterWall || s.kind == SolidKind::kBlocker) {
        EXPECT_FALSE(testing::FootprintsOverlap(b, s)) << "box " << i << " overlaps a wall";
      }
    }
  }
}

void CheckStart(const World& w, const ScenarioConfig& cfg) {
  const double drone = 0.1, margin = cfg.start_margin() + drone;
  const Eigen::Vector3d p = w.start.position.cast<double>();
  EXPECT_GE(p.z(), margin - 1e-6);
  EXPECT_LE(p.z(), w.height - margin + 1e-6);
  EXPECT_GE(w.start.yaw, 0);
  EXPECT_LT(w.start.yaw, kTwoPi);
  for (const Solid& s : w.solids) {
    EXPECT_GT(testing::PointBoxDistance(s, p), drone) << "start pose touches a solid of kind " << int(s.kind);
    if (s.kind == SolidKind::kBox) {
      EXPECT_GT((p.head<2>() - s.center.head<2>().cast<double>()).norm(),
                margin + std::hypot(double(s.half.x()), double(s.half.y())));
    }
  }
  EXPECT_GE(p.x(), 0);
  EXPECT_LE(p.x(), w.size_x);
  EXPECT_GE(p.y(), 0);
  EXPECT_LE(p.y(), w.size_y);
}

void CheckTargets(const World& w, const ScenarioConfig& cfg) {
  ASSERT_EQ(int(w.targets.size()), cfg.n_targets());
  for (const Eigen::Vector2f& t : w.targets) {
    EXPECT_GE(t.x(), 0);
    EXPECT_LE(t.x(), w.size_x);
    EXPECT_GE(t.y(), 0);
    EXPECT_LE(t.y(), w.size_y);
    for (const Solid& s : w.solids) {
      const bool on_floor = s.kind == SolidKind::kWall || s.kind == SolidKind::kOuterWall || s.kind == SolidKind::kBox ||
                            (s.kind == SolidKind::kBlocker && s.center.z() - s.half.z() < 1e-6);
      if (on_floor) {
        EXPECT_FALSE(testing::PointInFootprint(s, t.cast<double>())) << "target under a solid";
      }
    }
  }
}

void CheckWorld(const World& w, const ScenarioConfig& cfg) {
  ASSERT_EQ(int(w.rooms.size()), cfg.n_rooms());
  EXPECT_EQ(int(w.doorways.size()), cfg.n_rooms() - 1);
  CheckRoomsTileTheFloor(w);
  CheckEveryRoomReachable(w);
  CheckDoorways(w, cfg);
  CheckWallsCoverSharedEdges(w);
  CheckBoxes(w, cfg);
  CheckStart(w, cfg);
  CheckTargets(w, cfg);
}

// ---- 1,000 seeds per preset ---------------------------------------------------------------

class PresetTest : public ::testing::TestWithParam<std::string> {};

TEST_P(PresetTest, ThousandSeedsSatisfyEveryProperty) {
  ScenarioConfig scenario = Preset(GetParam());
  scenario.set_n_targets(10);  // exercise target placement too (training uses 0)
  const ScenarioConfig cfg = ResolveScenario(scenario);
  double worst_aspect = 0;
  for (uint64_t seed = 0; seed < 1000; ++seed) {
    SCOPED_TRACE(GetParam() + " seed " + std::to_string(seed));
    const World w = GenerateWorld(scenario, seed);
    EXPECT_EQ(w.scenario, GetParam());
    EXPECT_EQ(w.seed, seed);
    CheckWorld(w, cfg);
    for (const Rect& r : w.rooms) worst_aspect = std::max(worst_aspect, AspectRatio(r));
    if (HasFatalFailure() || HasFailure()) return;  // one seed's report is enough
  }
  // Rooms stay near-square (TreemapTest.AspectRatioBoundedForRoomSizes: at most 1.8 for 4 rooms).
  if (cfg.n_rooms() == 4) {
    EXPECT_LE(worst_aspect, 1.8 + 1e-5);
  }
}

INSTANTIATE_TEST_SUITE_P(AllPresets, PresetTest, ::testing::ValuesIn(ScenarioPresetNames()),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

TEST(GenerateWorldTest, SingleRoomHasNoInnerWalls) {
  const World w = GenerateWorld(Preset("single-room"), 7);
  EXPECT_EQ(w.rooms.size(), 1u);
  EXPECT_TRUE(w.doorways.empty());
  EXPECT_TRUE(OfKind(w, SolidKind::kWall).empty());
  EXPECT_TRUE(OfKind(w, SolidKind::kBlocker).empty());
  EXPECT_EQ(OfKind(w, SolidKind::kOuterWall).size(), 4u);
  EXPECT_EQ(OfKind(w, SolidKind::kBox).size(), 8u);
}

TEST(GenerateWorldTest, CustomScenarioWithManyRoomsAndTargets) {
  ScenarioConfig cfg;  // no preset: "custom"
  cfg.set_n_rooms(7);
  cfg.set_n_boxes(6);
  cfg.set_varying_doorways(true);
  cfg.set_floor_x(14);
  cfg.set_floor_y(9);
  cfg.set_door_width(1.0f);
  cfg.set_n_targets(50);
  for (uint64_t seed = 0; seed < 100; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const World w = GenerateWorld(cfg, seed);
    EXPECT_EQ(w.scenario, "custom");
    CheckWorld(w, cfg);
    if (HasFailure()) return;
  }
}

// ---- determinism ----------------------------------------------------------------------------

void ExpectSameWorld(const World& a, const World& b) {
  auto bits = [](float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
  };
  auto same3 = [&](const Eigen::Vector3f& u, const Eigen::Vector3f& v) {
    return bits(u.x()) == bits(v.x()) && bits(u.y()) == bits(v.y()) && bits(u.z()) == bits(v.z());
  };
  auto same2 = [&](const Eigen::Vector2f& u, const Eigen::Vector2f& v) {
    return bits(u.x()) == bits(v.x()) && bits(u.y()) == bits(v.y());
  };
  EXPECT_EQ(a.scenario, b.scenario);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(bits(a.size_x), bits(b.size_x));
  EXPECT_EQ(bits(a.size_y), bits(b.size_y));
  EXPECT_EQ(bits(a.height), bits(b.height));
  ASSERT_EQ(a.rooms.size(), b.rooms.size());
  for (size_t i = 0; i < a.rooms.size(); ++i) {
    EXPECT_TRUE(bits(a.rooms[i].x0) == bits(b.rooms[i].x0) && bits(a.rooms[i].y0) == bits(b.rooms[i].y0) &&
                bits(a.rooms[i].x1) == bits(b.rooms[i].x1) && bits(a.rooms[i].y1) == bits(b.rooms[i].y1));
  }
  ASSERT_EQ(a.solids.size(), b.solids.size());
  for (size_t i = 0; i < a.solids.size(); ++i) {
    EXPECT_EQ(a.solids[i].kind, b.solids[i].kind);
    EXPECT_TRUE(same3(a.solids[i].center, b.solids[i].center) && same3(a.solids[i].half, b.solids[i].half) &&
                bits(a.solids[i].yaw) == bits(b.solids[i].yaw));
  }
  ASSERT_EQ(a.doorways.size(), b.doorways.size());
  for (size_t i = 0; i < a.doorways.size(); ++i) {
    EXPECT_EQ(a.doorways[i].room_a, b.doorways[i].room_a);
    EXPECT_EQ(a.doorways[i].room_b, b.doorways[i].room_b);
    EXPECT_TRUE(same2(a.doorways[i].from, b.doorways[i].from) && same2(a.doorways[i].to, b.doorways[i].to));
    EXPECT_EQ(a.doorways[i].blocker, b.doorways[i].blocker);
  }
  ASSERT_EQ(a.targets.size(), b.targets.size());
  for (size_t i = 0; i < a.targets.size(); ++i) EXPECT_TRUE(same2(a.targets[i], b.targets[i]));
  EXPECT_TRUE(same3(a.start.position, b.start.position));
  EXPECT_EQ(bits(a.start.yaw), bits(b.start.yaw));
}

TEST(DeterminismTest, SameSeedSameWorld) {
  for (const std::string& name : ScenarioPresetNames()) {
    for (uint64_t seed : {0ull, 1ull, 42ull, 123456789ull, ~0ull}) {
      ScenarioConfig cfg = Preset(name);
      cfg.set_n_targets(5);
      const World a = GenerateWorld(cfg, seed), b = GenerateWorld(cfg, seed);
      ExpectSameWorld(a, b);
      EXPECT_EQ(WorldDigest(a), WorldDigest(b));
    }
  }
}

TEST(DeterminismTest, DifferentSeedsDifferentWorlds) {
  std::set<uint64_t> digests;
  std::set<float> first_room_widths;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    const World w = GenerateWorld(Preset("multi-room"), seed);
    digests.insert(WorldDigest(w));
    first_room_widths.insert(w.rooms[0].Width());
  }
  EXPECT_EQ(digests.size(), 300u);
  EXPECT_GT(first_room_widths.size(), 290u);  // the floor plans themselves differ, not only the seed field
}

TEST(DeterminismTest, DigestSeesEveryChange) {
  const World w = GenerateWorld(Preset("varying-doorway"), 5);
  const uint64_t d = WorldDigest(w);
  World v = w;
  v.solids.back().yaw = std::nextafter(v.solids.back().yaw, 10.0f);
  EXPECT_NE(WorldDigest(v), d);
  v = w;
  v.doorways[0].blocker =
      v.doorways[0].blocker == Doorway::Blocker::kTop ? Doorway::Blocker::kBottom : Doorway::Blocker::kTop;
  EXPECT_NE(WorldDigest(v), d);
  v = w;
  v.start.position.z() += 1e-3f;
  EXPECT_NE(WorldDigest(v), d);
  v = w;
  v.targets.push_back({1, 1});
  EXPECT_NE(WorldDigest(v), d);
  v = w;
  v.scenario = "custom";
  EXPECT_NE(WorldDigest(v), d);
}

TEST(DeterminismTest, StagesDrawFromSeparateStreams) {
  ScenarioConfig few = Preset("multi-room"), many = Preset("multi-room");
  many.set_n_targets(25);
  const World a = GenerateWorld(few, 11), b = GenerateWorld(many, 11);
  // More targets: same floor plan, boxes and start.
  ASSERT_EQ(a.solids.size(), b.solids.size());
  for (size_t i = 0; i < a.solids.size(); ++i) {
    EXPECT_EQ(a.solids[i].center, b.solids[i].center);
    EXPECT_EQ(a.solids[i].yaw, b.solids[i].yaw);
  }
  EXPECT_EQ(a.start.position, b.start.position);
  // More boxes: same floor plan (rooms, doorways, walls).
  ScenarioConfig crowded = Preset("multi-room");
  crowded.set_n_boxes(9);
  const World c = GenerateWorld(crowded, 11);
  ASSERT_EQ(a.rooms.size(), c.rooms.size());
  for (size_t i = 0; i < a.rooms.size(); ++i) EXPECT_EQ(a.rooms[i].x1, c.rooms[i].x1);
  ASSERT_EQ(a.doorways.size(), c.doorways.size());
  for (size_t i = 0; i < a.doorways.size(); ++i) EXPECT_EQ(a.doorways[i].from, c.doorways[i].from);
  EXPECT_EQ(OfKind(c, SolidKind::kBox).size(), 9u);
}

// Golden digests. A change here means worlds changed: on purpose (update the constants and say
// so in the commit) or by accident (a compiler flag, an RNG change, FMA contraction on some
// machine: fix it). Printed by DescribeWorld on failure.
TEST(DeterminismTest, GoldenDigests) {
  const World multi = GenerateWorld(Preset("multi-room"), 42);
  EXPECT_EQ(WorldDigest(multi), 0xabd61bb2c6c6b855ull) << DescribeWorld(multi);
  const World single = GenerateWorld(Preset("single-room"), 42);
  EXPECT_EQ(WorldDigest(single), 0xf60c14b426deeb24ull) << DescribeWorld(single);
  const World varying = GenerateWorld(Preset("varying-doorway"), 42);
  EXPECT_EQ(WorldDigest(varying), 0xa9ffebbc35657cf8ull) << DescribeWorld(varying);
}

TEST(DescribeWorldTest, NamesTheEssentials) {
  const World w = GenerateWorld(Preset("varying-doorway"), 3);
  const std::string s = DescribeWorld(w);
  EXPECT_NE(s.find("\"varying-doorway\" seed 3"), std::string::npos) << s;
  EXPECT_NE(s.find("4 rooms, 3 doorways (3 blocked), 4 boxes"), std::string::npos) << s;
}

// ---- bad input --------------------------------------------------------------------------------

void ExpectConfigError(const ScenarioConfig& cfg, const std::string& field) {
  try {
    GenerateWorld(cfg, 1);
    ADD_FAILURE() << "expected ConfigError naming " << field;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(BadConfigTest, ConfigErrorsNameTheField) {
  ScenarioConfig c = Preset("multi-room");
  c.set_n_rooms(0);
  ExpectConfigError(c, "scenario.n_rooms");
  c = Preset("multi-room");
  c.set_floor_x(-10);
  ExpectConfigError(c, "scenario.floor_x");
  c = Preset("multi-room");
  c.set_box_size_min(-0.5f);
  ExpectConfigError(c, "scenario.box_size_min");
  c = Preset("multi-room");
  c.set_box_size_min(1.0f);
  c.set_box_size_max(0.8f);
  ExpectConfigError(c, "scenario.box_size_max");
  c = Preset("multi-room");
  c.set_box_size_min(4.0f);  // a 4 m box's circle does not fit a ~17 m^2 room
  c.set_box_size_max(4.5f);
  ExpectConfigError(c, "scenario.box_size_min");
  c = Preset("multi-room");
  c.set_height(-3);
  ExpectConfigError(c, "scenario.height");
  ExpectConfigError(Preset("mansion"), "scenario.preset");
}

TEST(BadConfigTest, ImpossibleGenerationNamesScenarioAndSeed) {
  ScenarioConfig c = Preset("multi-room");
  c.set_door_width(9.5f);
  c.set_max_iterations(50);
  try {
    GenerateWorld(c, 77);
    FAIL() << "expected GenerationError";
  } catch (const GenerationError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("\"multi-room\""), std::string::npos) << msg;
    EXPECT_NE(msg.find("seed 77"), std::string::npos) << msg;
    EXPECT_NE(msg.find("scenario.door_width"), std::string::npos) << msg;
  }
  ScenarioConfig crowded;  // custom
  crowded.set_n_rooms(1);
  crowded.set_n_boxes(150);
  crowded.set_max_iterations(2);
  try {
    GenerateWorld(crowded, 5);
    FAIL() << "expected GenerationError";
  } catch (const GenerationError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("\"custom\", seed 5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("scenario.n_boxes = 150"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace qs

#include "actor/world/generate_world.h"

#include <cmath>
#include <cstring>
#include <numbers>
#include <sstream>

#include "actor/world/floor_plan.h"
#include "actor/world/objects.h"
#include "common/config/scenario.h"
#include "common/error.h"
#include "common/random.h"

namespace qs {
namespace {

enum Stream : uint64_t { kFloorPlanStream = 1, kBoxStream = 2, kStartStream = 3, kTargetStream = 4 };

// FNV-1a 64 (Fowler, Noll, Vo).
class Fnv1a {
 public:
  void Bytes(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
      hash_ ^= p[i];
      hash_ *= 0x100000001b3ull;
    }
  }
  // Integers little-endian whatever the host, so the digest is a property of the World only.
  void U64(uint64_t v) {
    unsigned char b[8];
    for (int i = 0; i < 8; ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));
    Bytes(b, 8);
  }
  void F32(float f) {
    uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    U64(bits);
  }
  void Vec(const Eigen::Vector2f& v) { F32(v.x()), F32(v.y()); }
  void Vec(const Eigen::Vector3f& v) { F32(v.x()), F32(v.y()), F32(v.z()); }
  uint64_t Value() const { return hash_; }

 private:
  uint64_t hash_ = 0xcbf29ce484222325ull;
};

}  // namespace

World GenerateWorld(const ScenarioConfig& scenario, uint64_t seed) {
  const ScenarioConfig cfg = ResolveScenario(scenario);
  World world;
  world.scenario = cfg.has_preset() ? cfg.preset() : "custom";
  world.seed = seed;
  world.size_x = cfg.floor_x();
  world.size_y = cfg.floor_y();
  world.height = cfg.height();
  try {
    Rng plan_rng(DeriveSeed(seed, kFloorPlanStream));
    FloorPlan plan = GenerateFloorPlan(cfg, plan_rng);
    const std::vector<Rect> interiors =
        RoomInteriors(plan.rooms, cfg.floor_x(), cfg.floor_y(), cfg.wall_thickness(), cfg.wall_tolerance());
    world.rooms = std::move(plan.rooms);
    world.doorways = std::move(plan.doorways);
    world.solids = std::move(plan.solids);

    Rng box_rng(DeriveSeed(seed, kBoxStream));
    for (Solid& box : PlaceBoxes(cfg, interiors, box_rng)) world.solids.push_back(box);

    Rng start_rng(DeriveSeed(seed, kStartStream));
    world.start = PlaceStart(cfg, interiors, world.solids, start_rng);

    Rng target_rng(DeriveSeed(seed, kTargetStream));
    world.targets = PlaceTargets(cfg, world.solids, target_rng);
  } catch (const GenerationError& e) {
    std::ostringstream os;
    os << "world generation failed for scenario \"" << world.scenario << "\", seed " << seed << ": " << e.what();
    throw GenerationError(os.str());
  }
  return world;
}

uint64_t WorldDigest(const World& w) {
  Fnv1a h;
  h.U64(w.scenario.size());
  h.Bytes(w.scenario.data(), w.scenario.size());
  h.U64(w.seed);
  h.F32(w.size_x), h.F32(w.size_y), h.F32(w.height);
  h.U64(w.rooms.size());
  for (const Rect& r : w.rooms) h.F32(r.x0), h.F32(r.y0), h.F32(r.x1), h.F32(r.y1);
  h.U64(w.solids.size());
  for (const Solid& s : w.solids) {
    h.U64(static_cast<uint64_t>(s.kind));
    h.Vec(s.center), h.Vec(s.half), h.F32(s.yaw);
  }
  h.U64(w.doorways.size());
  for (const Doorway& d : w.doorways) {
    h.U64(static_cast<uint64_t>(static_cast<int64_t>(d.room_a)));
    h.U64(static_cast<uint64_t>(static_cast<int64_t>(d.room_b)));
    h.Vec(d.from), h.Vec(d.to);
    h.U64(static_cast<uint64_t>(d.blocker));
  }
  h.U64(w.targets.size());
  for (const Eigen::Vector2f& t : w.targets) h.Vec(t);
  h.Vec(w.start.position), h.F32(w.start.yaw);
  return h.Value();
}

std::string DescribeWorld(const World& w) {
  int boxes = 0, blocked = 0;
  for (const Solid& s : w.solids) boxes += s.kind == SolidKind::kBox;
  for (const Doorway& d : w.doorways) blocked += d.blocker != Doorway::Blocker::kNone;
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(2);
  os << "world \"" << w.scenario << "\" seed " << w.seed << ": " << w.size_x << " x " << w.size_y << " x " << w.height
     << " m, " << w.rooms.size() << " rooms, " << w.doorways.size() << " doorways (" << blocked << " blocked), "
     << boxes << " boxes, " << w.targets.size() << " targets, start (" << w.start.position.x() << ", "
     << w.start.position.y() << ", " << w.start.position.z() << ") yaw " << w.start.yaw * 180.0 / std::numbers::pi
     << " deg, digest " << std::hex << WorldDigest(w);
  return os.str();
}

}  // namespace qs

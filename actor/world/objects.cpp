#include "actor/world/objects.h"

#include <cmath>
#include <sstream>

#include "common/error.h"

namespace qs {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

// A yaw uniform in [0, 2 pi) as a float; the one float that rounds up to 2 pi maps to 0.
float RandomYaw(Rng& rng) {
  const float yaw = static_cast<float>(rng.Uniform(0.0, kTwoPi));
  return static_cast<double>(yaw) < kTwoPi ? yaw : 0.0f;
}

// p in the solid's own frame (x, y relative to its centre and rotated by -yaw; z relative).
Eigen::Vector3d ToLocal(const Solid& s, const Eigen::Vector3d& p) {
  const Eigen::Vector2d axis = YawDirection(s.yaw);
  const double dx = p.x() - s.center.x(), dy = p.y() - s.center.y();
  return {dx * axis.x() + dy * axis.y(), -dx * axis.y() + dy * axis.x(), p.z() - s.center.z()};
}

bool StandsOnFloor(const Solid& s) {
  if (s.kind == SolidKind::kFloor || s.kind == SolidKind::kCeiling) return false;
  return static_cast<double>(s.center.z()) - s.half.z() <= 1e-6;
}

}  // namespace

Eigen::Vector2d YawDirection(double yaw) {
  // pi/2 split in two doubles (Cody-Waite) so the reduction stays accurate.
  constexpr double kHalfPiHi = 1.5707963267948966;
  constexpr double kHalfPiLo = 6.123233995736766e-17;
  const double k = std::round(yaw / kHalfPiHi);
  const double r = (yaw - k * kHalfPiHi) - k * kHalfPiLo;
  const double r2 = r * r;
  // Taylor series to r^15 / r^16: the remainder on |r| <= pi/4 is below 1e-17.
  const double sin_r =
      r * (1 + r2 * (-1.0 / 6 + r2 * (1.0 / 120 + r2 * (-1.0 / 5040 + r2 * (1.0 / 362880 +
      r2 * (-1.0 / 39916800 + r2 * (1.0 / 6227020800 + r2 * (-1.0 / 1307674368000))))))));
  const double cos_r =
      1 + r2 * (-1.0 / 2 + r2 * (1.0 / 24 + r2 * (-1.0 / 720 + r2 * (1.0 / 40320 + r2 * (-1.0 / 3628800 +
      r2 * (1.0 / 479001600 + r2 * (-1.0 / 87178291200 + r2 * (1.0 / 20922789888000))))))));
  switch (static_cast<long long>(k) & 3) {
    case 0: return {cos_r, sin_r};
    case 1: return {-sin_r, cos_r};
    case 2: return {-cos_r, -sin_r};
    default: return {sin_r, -cos_r};
  }
}

bool FootprintContains(const Solid& s, const Eigen::Vector2d& p) {
  const Eigen::Vector3d l = ToLocal(s, {p.x(), p.y(), s.center.z()});
  return std::fabs(l.x()) <= s.half.x() && std::fabs(l.y()) <= s.half.y();
}

double DistanceToSolid(const Solid& s, const Eigen::Vector3d& p) {
  const Eigen::Vector3d l = ToLocal(s, p);
  const Eigen::Vector3d outside = (l.cwiseAbs() - s.half.cast<double>()).cwiseMax(0.0);
  return outside.norm();
}

double FootprintRadius(const Solid& s) {
  const double hx = s.half.x(), hy = s.half.y();
  return std::sqrt(hx * hx + hy * hy);
}

std::optional<Eigen::Vector2f> RandomLocation(const std::vector<Rect>& interiors, float floor_x, float floor_y,
                                              double margin, Rng& rng) {
  for (int i = 0; i < kLocationTries; ++i) {
    const float x = static_cast<float>(rng.Uniform(0.0, floor_x));
    const float y = static_cast<float>(rng.Uniform(0.0, floor_y));
    for (const Rect& room : interiors) {
      if (room.x0 + margin < x && x < room.x1 - margin && room.y0 + margin < y && y < room.y1 - margin) {
        return Eigen::Vector2f(x, y);
      }
    }
  }
  return std::nullopt;
}

std::vector<Solid> PlaceBoxes(const ScenarioConfig& cfg, const std::vector<Rect>& interiors, Rng& rng) {
  std::vector<Solid> boxes;
  for (int layout = 0; layout < cfg.max_iterations(); ++layout) {
    boxes.clear();
    bool all_placed = true;
    for (int i = 0; i < cfg.n_boxes() && all_placed; ++i) {
      bool placed = false;
      for (int j = 0; j < kBoxTries && !placed; ++j) {
        Solid box;
        box.kind = SolidKind::kBox;
        const float dx = static_cast<float>(rng.Uniform(cfg.box_size_min(), cfg.box_size_max()));
        const float dy = static_cast<float>(rng.Uniform(cfg.box_size_min(), cfg.box_size_max()));
        const float dz = static_cast<float>(rng.Uniform(cfg.box_height_min(), cfg.box_height_max()));
        box.half = Eigen::Vector3f(dx / 2, dy / 2, dz / 2);  // halving a float is exact
        const double radius = FootprintRadius(box);
        const auto pos = RandomLocation(interiors, cfg.floor_x(), cfg.floor_y(), radius + cfg.box_wall_margin(), rng);
        if (!pos) continue;
        bool clear = true;
        for (const Solid& other : boxes) {
          const double dist = (pos->cast<double>() - other.center.head<2>().cast<double>()).norm();
          if (dist <= FootprintRadius(other) + radius) {
            clear = false;
            break;
          }
        }
        if (!clear) continue;
        box.center = Eigen::Vector3f(pos->x(), pos->y(), dz / 2);
        box.yaw = RandomYaw(rng);
        boxes.push_back(box);
        placed = true;
      }
      all_placed = placed;
    }
    if (all_placed) return boxes;
  }
  std::ostringstream os;
  os << "could not place scenario.n_boxes = " << cfg.n_boxes() << " boxes (sides up to scenario.box_size_max = "
     << cfg.box_size_max() << ", scenario.box_wall_margin = " << cfg.box_wall_margin() << ") in "
     << cfg.max_iterations() << " layouts of " << kBoxTries << " tries per box";
  throw GenerationError(os.str());
}

Pose PlaceStart(const ScenarioConfig& cfg, const std::vector<Rect>& interiors, const std::vector<Solid>& solids,
                Rng& rng) {
  const double margin = static_cast<double>(cfg.start_margin()) + kStartDroneRadius;
  const double z_lo = margin, z_hi = cfg.height() - margin;
  if (z_lo > z_hi) {
    std::ostringstream os;
    os << "scenario.start_margin = " << cfg.start_margin() << " with the drone radius " << kStartDroneRadius
       << " leaves no start height in scenario.height = " << cfg.height();
    throw GenerationError(os.str());
  }
  for (int i = 0; i < kStartTries; ++i) {
    const auto xy = RandomLocation(interiors, cfg.floor_x(), cfg.floor_y(), margin, rng);
    if (!xy) continue;
    const float z = static_cast<float>(rng.Uniform(z_lo, z_hi));
    const Eigen::Vector3d p(xy->x(), xy->y(), z);
    bool clear = true;
    for (const Solid& s : solids) {
      if (s.kind == SolidKind::kBox &&
          (p.head<2>() - s.center.head<2>().cast<double>()).norm() <= margin + FootprintRadius(s)) {
        clear = false;
        break;
      }
      if (DistanceToSolid(s, p) <= kStartDroneRadius) {
        clear = false;
        break;
      }
    }
    if (!clear) continue;
    Pose pose;
    pose.position = Eigen::Vector3f(xy->x(), xy->y(), z);
    pose.yaw = RandomYaw(rng);
    return pose;
  }
  std::ostringstream os;
  os << "no start pose clear of the boxes by scenario.start_margin = " << cfg.start_margin() << " (+ drone radius "
     << kStartDroneRadius << ") after " << kStartTries << " tries";
  throw GenerationError(os.str());
}

std::vector<Eigen::Vector2f> PlaceTargets(const ScenarioConfig& cfg, const std::vector<Solid>& solids, Rng& rng) {
  std::vector<const Solid*> grounded;
  for (const Solid& s : solids) {
    if (StandsOnFloor(s)) grounded.push_back(&s);
  }
  std::vector<Eigen::Vector2f> targets;
  targets.reserve(cfg.n_targets());
  for (int i = 0; i < cfg.n_targets(); ++i) {
    bool placed = false;
    for (int j = 0; j < kTargetTries && !placed; ++j) {
      const Eigen::Vector2f t(static_cast<float>(rng.Uniform(0.0, cfg.floor_x())),
                              static_cast<float>(rng.Uniform(0.0, cfg.floor_y())));
      bool free = true;
      for (const Solid* s : grounded) {
        if (FootprintContains(*s, t.cast<double>())) {
          free = false;
          break;
        }
      }
      if (free) {
        targets.push_back(t);
        placed = true;
      }
    }
    if (!placed) {
      std::ostringstream os;
      os << "could not place target " << i << " of scenario.n_targets = " << cfg.n_targets() << " on free floor after "
         << kTargetTries << " tries";
      throw GenerationError(os.str());
    }
  }
  return targets;
}

}  // namespace qs

#include "actor/belief/belief_map.h"

#include <cmath>

#include "common/config/text_config.h"
#include "common/config/env_config.h"

namespace qs {
namespace {

// True when the floor point (x, y) lies under the footprint of s (inclusive).
bool UnderFootprint(const Solid& s, float x, float y) {
  const float dx = x - s.center.x(), dy = y - s.center.y();
  const float c = std::cos(s.yaw), sn = std::sin(s.yaw);
  const float lx = c * dx + sn * dy, ly = -sn * dx + c * dy;
  return std::abs(lx) <= s.half.x() && std::abs(ly) <= s.half.y();
}

bool CoversFloor(const Solid& s) {
  switch (s.kind) {
    case SolidKind::kWall:
    case SolidKind::kOuterWall:
    case SolidKind::kBox:
      return true;
    case SolidKind::kBlocker:
      return s.center.z() - s.half.z() <= 1e-4f;  // a bottom blocker stands on the floor
    case SolidKind::kFloor:
    case SolidKind::kCeiling:
      return false;
  }
  return false;
}

}  // namespace

float CellEntropyBits(float l) {
  // p = sigmoid(l). H = log2(1 + e^-|l|) + |l| e^-|l| / ((1 + e^-|l|) ln 2): the form that stays
  // accurate when p is within rounding of 0 or 1.
  const float a = std::abs(l);
  const float e = std::exp(-a);
  return (std::log1p(e) + a * e / (1.0f + e)) / std::numbers::ln2_v<float>;
}

BeliefMap::BeliefMap(const World& world, const BeliefConfig& cfg) {
  ValidateBelief(cfg);
  cell_ = cfg.cell_size();
  l_occ_ = cfg.l_occ();
  l_emp_ = cfg.l_emp();
  const float fx = world.size_x / cell_, fy = world.size_y / cell_;
  nx_ = static_cast<int>(std::lround(fx));
  ny_ = static_cast<int>(std::lround(fy));
  Require(std::abs(fx - nx_) < 1e-3f && std::abs(fy - ny_) < 1e-3f, "env.belief.cell_size", cell_,
          "must divide the floor size exactly");
  const int n = nx_ * ny_;
  observable_.assign(n, 1);
  log_odds_.assign(n, 0.0f);
  entropy_.assign(n, 1.0f);
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      const float x = (i + 0.5f) * cell_, y = (j + 0.5f) * cell_;
      for (const Solid& s : world.solids) {
        if (CoversFloor(s) && UnderFootprint(s, x, y)) {
          observable_[j * nx_ + i] = 0;
          break;
        }
      }
    }
  }
  for (int k = 0; k < n; ++k) num_observable_ += observable_[k];
  total_entropy_ = num_observable_;
}

double BeliefMap::Update(const std::vector<CellObservation>& observations) {
  double gain = 0;
  for (const CellObservation& o : observations) {
    const float l = log_odds_[o.cell] + (o.detected ? l_occ_ : l_emp_);
    const float h = CellEntropyBits(l);
    gain += static_cast<double>(entropy_[o.cell]) - h;
    log_odds_[o.cell] = l;
    entropy_[o.cell] = h;
  }
  total_entropy_ -= gain;
  return gain;
}

double BeliefMap::InformationGain(const std::vector<CellObservation>& observations) const {
  double gain = 0;
  for (const CellObservation& o : observations) {
    const float l = log_odds_[o.cell] + (o.detected ? l_occ_ : l_emp_);
    gain += static_cast<double>(entropy_[o.cell]) - CellEntropyBits(l);
  }
  return gain;
}

}  // namespace qs

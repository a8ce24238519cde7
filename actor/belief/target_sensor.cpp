#include "actor/belief/target_sensor.h"

#include <algorithm>
#include <cmath>

namespace qs {

float MaxSensingRange(float pz, float c, int width, int height, float hfov, float vfov) {
  const float along = std::sqrt(std::max(0.0f, pz) * c * height / (2.0f * std::tan(0.5f * vfov)));
  const float across = c * width / (2.0f * std::tan(0.5f * hfov));
  return std::min(along, across);
}

TargetSensor::TargetSensor(const DepthCamera& camera, const BeliefConfig& cfg)
    : camera_(camera),
      ground_tolerance_(cfg.ground_tolerance()),
      fp_rate_(cfg.false_positive_rate()),
      fn_rate_(cfg.false_negative_rate()),
      cell_size_(cfg.cell_size()) {
  const DepthCamera::Frame f = camera.FrameAt(Pose{});
  xu_.resize(camera.width());
  yv_.resize(camera.height());
  for (int u = 0; u < camera.width(); ++u) xu_[u] = (u + 0.5f - f.cx) / f.fx;
  for (int v = 0; v < camera.height(); ++v) yv_[v] = (v + 0.5f - f.cy) / f.fy;
}

void TargetSensor::SetWorld(const World& world, const BeliefMap& belief) {
  target_.assign(belief.num_cells(), 0);
  stamp_.assign(belief.num_cells(), 0);
  epoch_ = 0;
  for (const auto& t : world.targets) {
    const int cell = belief.CellAt(t.x(), t.y());
    if (cell >= 0) target_[cell] = 1;
  }
}

void TargetSensor::Observe(const float* depth, const Pose& pose, const BeliefMap& belief, Rng& rng,
                           std::vector<CellObservation>* out) {
  out->clear();
  if (++epoch_ == 0) {  // wrapped: stamps from 2^32 calls ago could collide
    std::fill(stamp_.begin(), stamp_.end(), 0);
    epoch_ = 1;
  }
  const DepthCamera::Frame f = camera_.FrameAt(pose);
  const float dmax = MaxSensingRange(pose.position.z(), cell_size_, camera_.width(), camera_.height(),
                                     camera_.fov_rad(), camera_.vertical_fov_rad());
  const float dmax2 = dmax * dmax;
  const float oz = f.origin.z();
  const int w = camera_.width();
  for (int v = 0; v < camera_.height(); ++v) {
    // right has no z component, so a row shares its ray's z: rays at or above the horizon never
    // reach the floor.
    const float dz = f.forward.z() - yv_[v] * f.up.z();
    if (dz >= 0.0f) continue;
    const float y2 = 1.0f + yv_[v] * yv_[v];
    // A floor point of this row has z-depth of at least zlo = (oz - tol) / |dz|, so a pixel can
    // only pass the range test where zlo^2 (y2 + xu^2) < d_max^2: a contiguous run of columns
    // around the centre, computed here so the loop below skips the rest (exactly the same
    // pixels pass; this only avoids testing ones that cannot).
    int u_lo = 0, u_hi = w;
    const float zlo = (oz - ground_tolerance_) / -dz;
    if (zlo > 0.0f) {
      const float xmax2 = dmax2 / (zlo * zlo) - y2;
      if (xmax2 <= 0.0f) continue;
      const float half = f.fx * std::sqrt(xmax2) * 1.001f + 1.0f;  // slack for rounding
      u_lo = std::max(0, static_cast<int>(std::floor(f.cx - half - 0.5f)));
      u_hi = std::min(w, static_cast<int>(std::ceil(f.cx + half - 0.5f)) + 1);
    }
    const Eigen::Vector3f row = f.forward - yv_[v] * f.up;
    const float* drow = depth + v * w;
    for (int u = u_lo; u < u_hi; ++u) {
      const float z = drow[u];
      const float pz = oz + z * dz;
      if (!(std::abs(pz) <= ground_tolerance_)) continue;
      // |ray|^2 = 1 + xu^2 + yv^2 (orthonormal camera basis), so range^2 = z^2 |ray|^2.
      if (z * z * (y2 + xu_[u] * xu_[u]) >= dmax2) continue;
      const float px = f.origin.x() + z * (row.x() + xu_[u] * f.right.x());
      const float py = f.origin.y() + z * (row.y() + xu_[u] * f.right.y());
      const int cell = belief.CellAt(px, py);
      if (cell < 0 || stamp_[cell] == epoch_ || !belief.observable(cell)) continue;
      stamp_[cell] = epoch_;
      bool detected = target_[cell] != 0;
      if (detected ? fn_rate_ > 0.0f : fp_rate_ > 0.0f) {
        if (rng.Bernoulli(detected ? fn_rate_ : fp_rate_)) detected = !detected;
      }
      out->push_back({cell, detected});
    }
  }
}

}  // namespace qs

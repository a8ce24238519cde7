// Target observations from a depth image (thesis §3.1).
//
// Each depth pixel becomes a 3D point (pinhole model, known pose). Points within
// ground_tolerance of the floor, whose range along the ray is below d_max (Eq. 3.1), are
// projected onto the floor; the cells they fall in are the visible cells of this step. A cell hit
// by several pixels is one observation. Unobservable cells (under boxes and walls) are skipped.
// The classifier is simulated from the ground-truth target cells, with optional false-positive
// and false-negative rates (sampled per cell observation from the env's Rng).
// One TargetSensor per env (it keeps a scratch stamp per cell); not thread-safe.
#pragma once

#include <cstdint>
#include <vector>

#include "actor/belief/belief_map.h"
#include "actor/sim/depth_camera.h"
#include "common/random.h"
#include "proto/env_config.pb.h"

namespace qs {

// Eq. 3.1: the largest range at which a pixel's ground footprint is still smaller than a cell,
// for a camera at height pz above the floor.
float MaxSensingRange(float pz, float cell_size, int width, int height, float hfov_rad, float vfov_rad);

class TargetSensor {
 public:
  TargetSensor(const DepthCamera& camera, const BeliefConfig& cfg);

  // Marks the cells holding the world's targets, on the grid of belief. Call once per world.
  void SetWorld(const World& world, const BeliefMap& belief);

  // Appends this step's cell observations to out (cleared first).
  void Observe(const float* depth, const Pose& pose, const BeliefMap& belief, Rng& rng,
               std::vector<CellObservation>* out);

  bool IsTargetCell(int cell) const { return target_[cell] != 0; }

 private:
  const DepthCamera& camera_;
  float ground_tolerance_, fp_rate_, fn_rate_, cell_size_;
  std::vector<float> xu_, yv_;    // normalised image coordinates per column / row
  std::vector<uint8_t> target_;   // per cell: holds a target
  std::vector<uint32_t> stamp_;   // per cell: last Observe call that saw it
  uint32_t epoch_ = 0;
};

}  // namespace qs

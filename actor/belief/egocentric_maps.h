// Egocentric entropy maps (thesis §3.2.1): the belief's per-cell entropy resampled around the
// drone and rotated so that its heading points up (row 0 is straight ahead, column 0 is left).
//
// local:  local_extent x local_extent metres (5 m) centred on the drone.
// global: centred on the drone too, with an extent of twice the floor diagonal (plus a 2 px
//         margin), so the whole floor is inside the map at any pose and any heading.
// Both are size_px x size_px (84), entropy in bits scaled to 0..255. Outside the floor the maps
// hold 0: there is nothing to learn there (see docs/decisions.md). The global map is area-averaged
// by an integer factor (4 for the defaults) before rotation, so small unexplored regions are not
// aliased away.
//
// Resampling is bilinear with a zero border: exactly cv::warpAffine's INTER_LINEAR with
// BORDER_CONSTANT 0 and WARP_INVERSE_MAP (the tests compare against it), written out because
// warpAffine rebuilds its remap tables on every call and costs 20-25 us per 84x84 map here, a
// fifth of a depth render (docs/benchmarks.md).
// Not thread-safe (scratch buffers); one per env.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "actor/belief/belief_map.h"
#include "actor/world/world.h"
#include "proto/env_config.pb.h"

namespace qs {

class EgocentricMaps {
 public:
  EgocentricMaps(const MapConfig& cfg, float floor_x, float floor_y, float cell_size);

  int size_px() const { return size_; }
  float local_extent() const { return local_extent_; }
  float global_extent() const { return global_extent_; }

  // Writes size_px^2 bytes to each of local_out and global_out; a null one is not computed.
  void Render(const BeliefMap& belief, const Pose& pose, uint8_t* local_out, uint8_t* global_out);

  // The affine map from output pixel (u, v) to grid coordinates (column, row) of a grid with
  // kx columns and ky rows per metre, for a map of the given extent: warpAffine's inverse map.
  static cv::Matx23d PixelToGrid(const Pose& pose, float extent_m, int size_px, double kx, double ky);

 private:
  int size_;
  float local_extent_, global_extent_;
  float cell_;
  int global_factor_ = 1;           // cells per side averaged into one global source sample
  std::vector<float> global_src_;   // entropy area-averaged by global_factor_
  std::vector<float> padded_;       // WarpBilinear's scratch
};


// Bilinear resampling of a float image src (sw x sh, row-major) through the inverse affine map m
// (output pixel -> source coordinates, pixel centres at integers), zero outside, scaled by scale
// and rounded into uint8 (saturating): size x size pixels into out. padded is scratch space.
void WarpBilinear(const float* src, int sw, int sh, const cv::Matx23d& m, int size, float scale, uint8_t* out,
                  std::vector<float>* padded);

}  // namespace qs

// Probabilistic target belief map (thesis §2.2-2.3): a 2D grid over the floor, log-odds per cell.
//
// Cell (i, j) covers x in [i c, (i+1) c), y in [j c, (j+1) c) with c the cell size; index j*nx + i.
// Every cell starts at log-odds 0 (p = 0.5, entropy 1 bit). Cells whose centre lies under a box,
// wall or bottom blocker are unobservable: the sensor never updates them and they are excluded
// from the mean entropy H_mu, exactly as the thesis defines it (§4.1). The entropy of every
// cell and the sum over observable cells are kept up to date incrementally, so H_mu is O(1).
// Not thread-safe; copyable (a copy is an independent belief).
#pragma once

#include <cstdint>
#include <vector>

#include "actor/world/world.h"
#include "proto/env_config.pb.h"

namespace qs {

// Binary entropy in bits of a cell with log-odds l (Eq. 2.7), accurate for large |l|. Float:
// cells store float entropy, and float exp/log1p are several times cheaper than double on the
// hot path (hundreds of cells per step); the result is within 1e-6 of the exact value.
float CellEntropyBits(float log_odds);

// One cell observation: cell index and whether the classifier reported a target there.
struct CellObservation {
  int cell = 0;
  bool detected = false;
};

class BeliefMap {
 public:
  // ConfigError if the belief fields are out of range or the floor is not a whole number of cells.
  BeliefMap(const World& world, const BeliefConfig& cfg);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int num_cells() const { return nx_ * ny_; }
  float cell_size() const { return cell_; }
  int num_observable() const { return num_observable_; }
  bool observable(int cell) const { return observable_[cell] != 0; }
  float log_odds(int cell) const { return log_odds_[cell]; }
  // Per-cell entropy in bits, row-major ny x nx (what the egocentric maps show).
  const std::vector<float>& entropy() const { return entropy_; }
  // Sum of entropy over observable cells, H(M) restricted to I_o.
  double total_entropy() const { return total_entropy_; }
  // H_mu: mean entropy over observable cells (0 if there are none).
  double mean_entropy() const { return num_observable_ ? total_entropy_ / num_observable_ : 0.0; }

  // Cell containing floor point (x, y), or -1 outside the floor (NaN included). Inline: the
  // sensor calls it for every floor pixel.
  int CellAt(float x, float y) const {
    if (!(x >= 0.0f && y >= 0.0f)) return -1;
    const int i = static_cast<int>(x / cell_), j = static_cast<int>(y / cell_);
    if (i >= nx_ || j >= ny_) return -1;
    return j * nx_ + i;
  }

  // Bayesian update (Eq. 2.3, 2.4) of each observed cell; returns the mutual information of the
  // observation, entropy before minus after (Eq. 2.5), in bits. Each cell must appear at most once
  // and be observable (the sensor guarantees both).
  double Update(const std::vector<CellObservation>& observations);
  // The mutual information Update would return, without changing the map.
  double InformationGain(const std::vector<CellObservation>& observations) const;

 private:
  int nx_, ny_;
  float cell_;
  float l_occ_, l_emp_;
  int num_observable_ = 0;
  std::vector<uint8_t> observable_;
  std::vector<float> log_odds_;
  std::vector<float> entropy_;
  double total_entropy_ = 0;
};


}  // namespace qs

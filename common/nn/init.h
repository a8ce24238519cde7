// Parameter initialisation as the common PPO implementations do it (CleanRL, Stable-Baselines3):
// orthogonal weights with a per-layer gain, zero biases.
//
// Deterministic from a seed on every machine: the Gaussian draws come from qs::Rng (Box-Muller,
// no std:: distributions) and the QR decomposition runs in double.
#pragma once

#include <cstdint>

#include "common/random.h"

namespace qs::nn {

// Fills w [rows, cols] (row-major) with a gain-scaled (semi-)orthogonal matrix: rows orthonormal
// when rows <= cols, columns orthonormal otherwise. This is torch.nn.init.orthogonal_: a weight of
// any rank is viewed as [shape[0], product of the rest], a Gaussian matrix is QR-decomposed and
// Q's columns get the signs of R's diagonal so that the distribution is uniform (Haar).
template <typename T>
void OrthogonalInit(T* w, int64_t rows, int64_t cols, double gain, Rng& rng);

// A standard normal draw (Box-Muller on two uniforms).
double StandardNormal(Rng& rng);

}  // namespace qs::nn

// ReLU, in place: the forward overwrites its input with max(x, 0) and the backward reads that
// output, so a layer's activation buffer doubles as the ReLU cache (no extra copy).
#pragma once

#include <cstdint>

namespace qs::nn {

// x [n] <- max(x, 0).
template <typename T>
void ReluForward(int64_t n, T* x);

// y [n]: the forward's output. dy [n] <- dy * (y > 0): the gradient with respect to the
// pre-activation replaces the one with respect to the output.
template <typename T>
void ReluBackward(int64_t n, const T* y, T* dy);

}  // namespace qs::nn

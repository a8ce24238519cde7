// ReLU, in place: the forward overwrites its input with max(x, 0) and the backward reads that
// output, so a layer's activation buffer doubles as the ReLU cache (no extra copy).
#pragma once

#include <cstdint>

#include "common/nn/bf16_gemm.h"

namespace qs::nn {

// x [n] <- max(x, 0).
template <typename T>
void ReluForward(int64_t n, T* x);

// y [n]: the forward's output. dy [n] <- dy * (y > 0): the gradient with respect to the
// pre-activation replaces the one with respect to the output.
template <typename T>
void ReluBackward(int64_t n, const T* y, T* dy);

// The same on activations stored in bf16 (bf16 precision): max(x, 0) of the rounded value equals
// the rounding of max(x, 0), so the ReLU may follow the rounding; NaN becomes 0, as in fp32.
void ReluForward(int64_t n, Bf16* x);
void ReluBackward(int64_t n, const Bf16* y, float* dy);

}  // namespace qs::nn

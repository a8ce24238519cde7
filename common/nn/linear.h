// Fully connected layer, PyTorch's nn.Linear: y = x · Wᵀ + b.
//
// Weight layout [out, in] and bias [out] as in PyTorch, so a state_dict maps onto it unchanged.
// Backward accumulates (+=) into dx, dw and db, llm.c style: callers zero gradients once per
// minibatch, and a tensor that feeds two consumers simply receives both contributions.
#pragma once

#include <cstdint>

#include "common/nn/gemm_mode.h"

namespace qs::nn {

struct LinearShape {
  int64_t in = 0;   // features in
  int64_t out = 0;  // features out
};

// x [N, in], w [out, in], b [out] -> y [N, out] (overwritten), the product in gemm.data.
template <typename T>
void LinearForward(const LinearShape& s, int64_t n, const T* x, const T* w, const T* b, T* y, const LayerGemm& gemm);

// dy [N, out] -> dx [N, in] += dy · W (skipped when dx is null, e.g. for inputs),
//                dw [out, in] += dyᵀ · x,  db [out] += Σ_rows dy;
// dx in gemm.data, dw in gemm.weight_grad.
template <typename T>
void LinearBackward(const LinearShape& s, int64_t n, const T* x, const T* w, const T* dy, T* dx, T* dw, T* db,
                    const LayerGemm& gemm);

}  // namespace qs::nn

// The actor and critic heads: Linear(in, hidden) -> ReLU -> Linear(hidden, out).
// With out = A it produces the policy logits, with out = 1 the value (the value head); the
// [N, 1] output of the latter is the values [N] as they are.
#pragma once

#include <cstdint>

#include "common/nn/gemm_mode.h"

namespace qs::nn {

struct MlpHeadShape {
  int64_t in = 0, hidden = 0, out = 0;
};

// x [N, in]; w1 [hidden, in], b1 [hidden], w2 [out, hidden], b2 [out] ->
// hidden [N, hidden] (post-ReLU, kept for the backward), y [N, out].
template <typename T>
void MlpHeadForward(const MlpHeadShape& s, int64_t n, const T* x, const T* w1, const T* b1, const T* w2, const T* b2,
                    T* hidden, T* y, const LayerGemm& gemm);

// dy [N, out] -> dx [N, in] += (skipped if null), dw1, db1, dw2, db2 +=. dhidden [N, hidden]: scratch.
template <typename T>
void MlpHeadBackward(const MlpHeadShape& s, int64_t n, const T* x, const T* w1, const T* w2, const T* hidden,
                     const T* dy, T* dhidden, T* dx, T* dw1, T* db1, T* dw2, T* db2, const LayerGemm& gemm);

}  // namespace qs::nn

// One LSTM layer over a time-major minibatch of sequences, PyTorch's nn.LSTM equations:
//   i, f, g, o = σ(W_ii x + b_ii + W_hi h + b_hi), σ(..f..), tanh(..g..), σ(..o..)
//   c' = f ⊙ c + i ⊙ g,   h' = o ⊙ tanh(c')
// Weight layout as PyTorch: w_ih [4H, I], w_hh [4H, H], b_ih [4H], b_hh [4H], gate blocks in the
// order i, f, g, o, so that weights exchange with torch unchanged (both biases are kept for that).
//
// Episode boundaries inside a sequence: starts[t, b] != 0 means the observation at (t, b) is the
// first of an episode, and the state entering that step is zeroed (hp = (1 - start) h_{t-1}),
// exactly what the actor does when an env resets. This holds at t = 0 too, against the stored
// initial state h0, c0, so the learner recomputes what the actor computed.
//
// The input projection x · W_ihᵀ for all T·B rows is one (threaded) GEMM; only the recurrent
// h · W_hhᵀ runs per step, on the calling thread (a thread hand-off per step costs more than it
// saves when the machine is loaded). The backward is backpropagation through time in exact reverse step order, with the
// weight gradients again as whole-sequence GEMMs.
#pragma once

#include <cstdint>

#include "common/nn/gemm_mode.h"

namespace qs::nn {

struct LstmShape {
  int64_t in = 0;      // I
  int64_t hidden = 0;  // H
};

// What the forward keeps for the backward, N = steps * batch rows, time-major (row t * B + b).
template <typename T>
struct LstmCache {
  T* gates;  // [N, 4H]  post-activation i, f, g, o
  T* hp;     // [N, H]   masked h entering each step
  T* cp;     // [N, H]   masked c entering each step
  T* c;      // [N, H]   cell state after each step
  T* h;      // [N, H]   output (hidden state after each step)
};

// x [N, I], starts [N], h0 [B, H], c0 [B, H] -> cache (h is the output). The final state is row
// block T-1 of cache.h and cache.c. The input projection in gemm.data, each step's h·W_hhᵀ in
// gemm.recurrent.
template <typename T>
void LstmForward(const LstmShape& s, int64_t steps, int64_t batch, const T* x, const uint8_t* starts, const T* h0,
                 const T* c0, const T* w_ih, const T* w_hh, const T* b_ih, const T* b_hh, const LstmCache<T>& cache,
                 const LayerGemm& gemm);

// dh [N, H]: gradient with respect to the outputs. dgates [N, 4H]: scratch. Accumulates into
// dx [N, I] (skipped if null), dw_ih, dw_hh, db_ih, db_hh, and dh0, dc0 [B, H] (skipped if null).
// dx in gemm.data, the per-step dgates·W_hh in gemm.recurrent, dw_ih and dw_hh in gemm.weight_grad.
template <typename T>
void LstmBackward(const LstmShape& s, int64_t steps, int64_t batch, const T* x, const uint8_t* starts, const T* w_ih,
                  const T* w_hh, const LstmCache<T>& cache, const T* dh, T* dgates, T* dx, T* dw_ih, T* dw_hh,
                  T* db_ih, T* db_hh, T* dh0, T* dc0, const LayerGemm& gemm);

}  // namespace qs::nn

#include "common/nn/lstm.h"

#include <cmath>
#include <vector>

#include "common/nn/gemm.h"
#include "common/nn/tensor.h"

namespace qs::nn {
namespace {

template <typename T>
inline T Sigmoid(T x) {
  return T(1) / (T(1) + std::exp(-x));
}

}  // namespace

template <typename T>
void LstmForward(const LstmShape& s, int64_t steps, int64_t batch, const T* x, const uint8_t* starts, const T* h0,
                 const T* c0, const T* w_ih, const T* w_hh, const T* b_ih, const T* b_hh, const LstmCache<T>& k,
                 const LayerGemm& gemm) {
  const int64_t H = s.hidden, G = 4 * H, N = steps * batch;
  // All input projections at once: gates [N, 4H] = x · W_ihᵀ + b_ih + b_hh.
  auto gates = Mat(k.gates, N, G);
  Gemm(gates, Mat(x, N, s.in), Mat(w_ih, G, s.in).transpose(), false, gemm.data);
  gates.rowwise() += Row(b_ih, G) + Row(b_hh, G);
  const auto Whh = Mat(w_hh, G, H);                                  // [4H, H]
  for (int64_t t = 0; t < steps; ++t) {
    const T* h_prev = t ? k.h + (t - 1) * batch * H : h0;            // [B, H]
    const T* c_prev = t ? k.c + (t - 1) * batch * H : c0;            // [B, H]
    T* hp = k.hp + t * batch * H;                                    // [B, H]
    T* cp = k.cp + t * batch * H;                                    // [B, H]
    for (int64_t b = 0; b < batch; ++b) {
      const T keep = starts[t * batch + b] ? T(0) : T(1);
      for (int64_t j = 0; j < H; ++j) {
        hp[b * H + j] = keep * h_prev[b * H + j];
        cp[b * H + j] = keep * c_prev[b * H + j];
      }
    }
    T* g = k.gates + t * batch * G;                                  // [B, 4H]
    GemmSerial(Mat(g, batch, G), Mat(static_cast<const T*>(hp), batch, H), Whh.transpose(), true, gemm.recurrent);
    T* c = k.c + t * batch * H;
    T* h = k.h + t * batch * H;
    for (int64_t b = 0; b < batch; ++b) {
      T* gb = g + b * G;
      for (int64_t j = 0; j < H; ++j) {
        const T i = Sigmoid(gb[j]), f = Sigmoid(gb[H + j]), gg = std::tanh(gb[2 * H + j]), o = Sigmoid(gb[3 * H + j]);
        gb[j] = i;
        gb[H + j] = f;
        gb[2 * H + j] = gg;
        gb[3 * H + j] = o;
        const T cn = f * cp[b * H + j] + i * gg;
        c[b * H + j] = cn;
        h[b * H + j] = o * std::tanh(cn);
      }
    }
  }
}

template <typename T>
void LstmBackward(const LstmShape& s, int64_t steps, int64_t batch, const T* x, const uint8_t* starts, const T* w_ih,
                  const T* w_hh, const LstmCache<T>& k, const T* dh, T* dgates, T* dx, T* dw_ih, T* dw_hh, T* db_ih,
                  T* db_hh, T* dh0, T* dc0, const LayerGemm& gemm) {
  const int64_t H = s.hidden, G = 4 * H, N = steps * batch;
  const auto Whh = Mat(w_hh, G, H);                                  // [4H, H]
  // Gradients flowing from step t+1 into the state after step t.
  AlignedVector<T> dh_next(batch * H, T(0)), dc_next(batch * H, T(0));  // [B, H] each
  AlignedVector<T> dhp(batch * H);                                    // [B, H]
  for (int64_t t = steps - 1; t >= 0; --t) {
    const T* g = k.gates + t * batch * G;
    const T* cp = k.cp + t * batch * H;
    const T* c = k.c + t * batch * H;
    T* dg = dgates + t * batch * G;                                  // [B, 4H] pre-activation
    for (int64_t b = 0; b < batch; ++b) {
      const T keep = starts[t * batch + b] ? T(0) : T(1);
      const T* gb = g + b * G;
      T* dgb = dg + b * G;
      for (int64_t j = 0; j < H; ++j) {
        const T i = gb[j], f = gb[H + j], gg = gb[2 * H + j], o = gb[3 * H + j];
        const T tc = std::tanh(c[b * H + j]);
        const T dht = dh[(t * batch + b) * H + j] + dh_next[b * H + j];
        const T dct = dc_next[b * H + j] + dht * o * (T(1) - tc * tc);
        dgb[j] = dct * gg * i * (T(1) - i);
        dgb[H + j] = dct * cp[b * H + j] * f * (T(1) - f);
        dgb[2 * H + j] = dct * i * (T(1) - gg * gg);
        dgb[3 * H + j] = dht * tc * o * (T(1) - o);
        // The state entering step t was masked by `keep`: its gradient passes only if kept.
        dc_next[b * H + j] = keep * dct * f;
      }
    }
    GemmSerial(Mat(dhp.data(), batch, H), Mat(static_cast<const T*>(dg), batch, G), Whh, false, gemm.recurrent);
    for (int64_t b = 0; b < batch; ++b) {
      const T keep = starts[t * batch + b] ? T(0) : T(1);
      for (int64_t j = 0; j < H; ++j) dh_next[b * H + j] = keep * dhp[b * H + j];
    }
  }
  if (dh0) Row(dh0, batch * H) += Row(dh_next.data(), batch * H);
  if (dc0) Row(dc0, batch * H) += Row(dc_next.data(), batch * H);
  const auto dG = Mat(static_cast<const T*>(dgates), N, G);         // [N, 4H]
  Gemm(Mat(dw_hh, G, H), dG.transpose(), Mat(static_cast<const T*>(k.hp), N, H), true, gemm.weight_grad);
  Gemm(Mat(dw_ih, G, s.in), dG.transpose(), Mat(x, N, s.in), true, gemm.weight_grad);
  const RowVec<T> dbias = dG.colwise().sum();
  Row(db_ih, G) += dbias;
  Row(db_hh, G) += dbias;
  if (dx) Gemm(Mat(dx, N, s.in), dG, Mat(w_ih, G, s.in), true, gemm.data);
}

template void LstmForward<float>(const LstmShape&, int64_t, int64_t, const float*, const uint8_t*, const float*,
                                 const float*, const float*, const float*, const float*, const float*,
                                 const LstmCache<float>&, const LayerGemm&);
template void LstmForward<double>(const LstmShape&, int64_t, int64_t, const double*, const uint8_t*, const double*,
                                  const double*, const double*, const double*, const double*, const double*,
                                  const LstmCache<double>&, const LayerGemm&);
template void LstmBackward<float>(const LstmShape&, int64_t, int64_t, const float*, const uint8_t*, const float*,
                                  const float*, const LstmCache<float>&, const float*, float*, float*, float*, float*,
                                  float*, float*, float*, float*, const LayerGemm&);
template void LstmBackward<double>(const LstmShape&, int64_t, int64_t, const double*, const uint8_t*, const double*,
                                   const double*, const LstmCache<double>&, const double*, double*, double*, double*,
                                   double*, double*, double*, double*, double*, const LayerGemm&);

}  // namespace qs::nn

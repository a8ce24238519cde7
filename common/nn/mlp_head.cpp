#include "common/nn/mlp_head.h"

#include <algorithm>

#include "common/nn/linear.h"
#include "common/nn/relu.h"

namespace qs::nn {

template <typename T>
void MlpHeadForward(const MlpHeadShape& s, int64_t n, const T* x, const T* w1, const T* b1, const T* w2, const T* b2,
                    T* hidden, T* y, const LayerGemm& gemm) {
  LinearForward<T>({s.in, s.hidden}, n, x, w1, b1, hidden, gemm);
  ReluForward<T>(n * s.hidden, hidden);
  LinearForward<T>({s.hidden, s.out}, n, hidden, w2, b2, y, gemm);
}

template <typename T>
void MlpHeadBackward(const MlpHeadShape& s, int64_t n, const T* x, const T* w1, const T* w2, const T* hidden,
                     const T* dy, T* dhidden, T* dx, T* dw1, T* db1, T* dw2, T* db2, const LayerGemm& gemm) {
  std::fill(dhidden, dhidden + n * s.hidden, T(0));
  LinearBackward<T>({s.hidden, s.out}, n, hidden, w2, dy, dhidden, dw2, db2, gemm);
  ReluBackward<T>(n * s.hidden, hidden, dhidden);
  LinearBackward<T>({s.in, s.hidden}, n, x, w1, dhidden, dx, dw1, db1, gemm);
}

template void MlpHeadForward<float>(const MlpHeadShape&, int64_t, const float*, const float*, const float*,
                                    const float*, const float*, float*, float*, const LayerGemm&);
template void MlpHeadForward<double>(const MlpHeadShape&, int64_t, const double*, const double*, const double*,
                                     const double*, const double*, double*, double*, const LayerGemm&);
template void MlpHeadBackward<float>(const MlpHeadShape&, int64_t, const float*, const float*, const float*,
                                     const float*, const float*, float*, float*, float*, float*, float*, float*,
                                     const LayerGemm&);
template void MlpHeadBackward<double>(const MlpHeadShape&, int64_t, const double*, const double*, const double*,
                                      const double*, const double*, double*, double*, double*, double*, double*,
                                      double*, const LayerGemm&);

}  // namespace qs::nn

#include "common/nn/linear.h"

#include "common/nn/gemm.h"
#include "common/nn/tensor.h"

namespace qs::nn {

template <typename T>
void LinearForward(const LinearShape& s, int64_t n, const T* x, const T* w, const T* b, T* y, const LayerGemm& gemm) {
  auto Y = Mat(y, n, s.out);                          // [N, out]
  Gemm(Y, Mat(x, n, s.in), Mat(w, s.out, s.in).transpose(), false, gemm.data);
  Y.rowwise() += Row(b, s.out);
}

template <typename T>
void LinearBackward(const LinearShape& s, int64_t n, const T* x, const T* w, const T* dy, T* dx, T* dw, T* db,
                    const LayerGemm& gemm) {
  const auto dY = Mat(dy, n, s.out);                  // [N, out]
  if (dx) Gemm(Mat(dx, n, s.in), dY, Mat(w, s.out, s.in), true, gemm.data);
  Gemm(Mat(dw, s.out, s.in), dY.transpose(), Mat(x, n, s.in), true, gemm.weight_grad);
  Row(db, s.out) += dY.colwise().sum();
}

template void LinearForward<float>(const LinearShape&, int64_t, const float*, const float*, const float*, float*,
                                   const LayerGemm&);
template void LinearForward<double>(const LinearShape&, int64_t, const double*, const double*, const double*, double*,
                                    const LayerGemm&);
template void LinearBackward<float>(const LinearShape&, int64_t, const float*, const float*, const float*, float*,
                                    float*, float*, const LayerGemm&);
template void LinearBackward<double>(const LinearShape&, int64_t, const double*, const double*, const double*,
                                     double*, double*, double*, const LayerGemm&);

}  // namespace qs::nn

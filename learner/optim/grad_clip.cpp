#include "learner/optim/grad_clip.h"

#include <cmath>

namespace qs {

double GlobalNorm(const float* grads, int64_t n) {
  // Serial and in index order: an OpenMP reduction adds the threads' partial sums in the order
  // they finish, so under load the norm (and through the clip every weight) could differ in the
  // last bit between two runs of the same update, and a resumed run would not match the
  // uninterrupted one (CheckpointStoreTest). 3.8 M squares in double take about 2 ms.
  double sum = 0;
#pragma omp simd reduction(+ : sum)
  for (int64_t i = 0; i < n; ++i) sum += static_cast<double>(grads[i]) * grads[i];
  return std::sqrt(sum);
}

double ClipGradNorm(float* grads, int64_t n, double max_norm) {
  const double norm = GlobalNorm(grads, n);
  if (!std::isfinite(norm)) return norm;
  const double coef = max_norm / (norm + 1e-6);
  if (coef < 1.0) {
    const float c = static_cast<float>(coef);
#pragma omp parallel for simd schedule(static) if (n > (1 << 18))
    for (int64_t i = 0; i < n; ++i) grads[i] *= c;
  }
  return norm;
}

}  // namespace qs

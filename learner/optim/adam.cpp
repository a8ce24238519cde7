#include "learner/optim/adam.h"

#include <cmath>

namespace qs {

Adam::Adam(int64_t num_params, const AdamConfig& cfg)
    : cfg_(cfg), m_(static_cast<size_t>(num_params), 0.0f), v_(static_cast<size_t>(num_params), 0.0f) {}

void Adam::Step(float* params, const float* grads, float lr) {
  ++step_;
  const float b1 = cfg_.beta1, b2 = cfg_.beta2, eps = cfg_.eps;
  // Bias corrections in double, then the same float expression torch evaluates per element.
  const float bc1 = static_cast<float>(1.0 - std::pow(static_cast<double>(b1), static_cast<double>(step_)));
  const float bc2_sqrt = static_cast<float>(std::sqrt(1.0 - std::pow(static_cast<double>(b2), static_cast<double>(step_))));
  const float step_size = lr / bc1;
  float* m = m_.data();
  float* v = v_.data();
  const int64_t n = size();
#pragma omp parallel for simd schedule(static) if (n > (1 << 18))
  for (int64_t i = 0; i < n; ++i) {
    const float g = grads[i];
    m[i] = b1 * m[i] + (1.0f - b1) * g;
    v[i] = b2 * v[i] + (1.0f - b2) * g * g;
    params[i] -= step_size * m[i] / (std::sqrt(v[i]) / bc2_sqrt + eps);
  }
}

}  // namespace qs

#include "common/nn/categorical.h"

#include <cmath>

namespace qs::nn {

template <typename T>
void LogSoftmax(int64_t n, int64_t a, const T* logits, T* logp_all) {
  for (int64_t i = 0; i < n; ++i) {
    const T* z = logits + i * a;
    T m = z[0];
    for (int64_t j = 1; j < a; ++j) m = z[j] > m ? z[j] : m;
    T sum = 0;
    for (int64_t j = 0; j < a; ++j) sum += std::exp(z[j] - m);
    const T lse = m + std::log(sum);
    for (int64_t j = 0; j < a; ++j) logp_all[i * a + j] = z[j] - lse;
  }
}

template <typename T>
void CategoricalStats(int64_t n, int64_t a, const T* logp_all, const int32_t* actions, T* logp, T* entropy) {
  for (int64_t i = 0; i < n; ++i) {
    const T* lp = logp_all + i * a;
    if (logp) logp[i] = lp[actions[i]];
    if (entropy) {
      T h = 0;
      for (int64_t j = 0; j < a; ++j) h -= std::exp(lp[j]) * lp[j];
      entropy[i] = h;
    }
  }
}

template <typename T>
void CategoricalBackward(int64_t n, int64_t a, const T* logp_all, const int32_t* actions, const T* dlogp,
                         const T* dentropy, T* dlogits) {
  for (int64_t i = 0; i < n; ++i) {
    const T* lp = logp_all + i * a;
    T* dz = dlogits + i * a;
    if (dlogp) {
      const T g = dlogp[i];
      for (int64_t j = 0; j < a; ++j) dz[j] -= g * std::exp(lp[j]);
      dz[actions[i]] += g;
    }
    if (dentropy) {
      T h = 0;
      for (int64_t j = 0; j < a; ++j) h -= std::exp(lp[j]) * lp[j];
      const T g = dentropy[i];
      for (int64_t j = 0; j < a; ++j) dz[j] -= g * std::exp(lp[j]) * (lp[j] + h);
    }
  }
}

template <typename T>
int32_t SampleCategorical(const T* logp_row, int64_t a, Rng& rng) {
  const double u = rng.Uniform();
  double cdf = 0;
  for (int64_t j = 0; j < a; ++j) {
    cdf += std::exp(static_cast<double>(logp_row[j]));
    if (u < cdf) return static_cast<int32_t>(j);
  }
  // Rounding left the total just under 1 and u above it: the last action with nonzero mass.
  for (int64_t j = a - 1; j > 0; --j)
    if (std::exp(logp_row[j]) > 0) return static_cast<int32_t>(j);
  return 0;
}

template <typename T>
int32_t ArgmaxCategorical(const T* logp_row, int64_t a) {
  int64_t best = 0;
  for (int64_t j = 1; j < a; ++j)
    if (logp_row[j] > logp_row[best]) best = j;
  return static_cast<int32_t>(best);
}

template void LogSoftmax<float>(int64_t, int64_t, const float*, float*);
template void LogSoftmax<double>(int64_t, int64_t, const double*, double*);
template void CategoricalStats<float>(int64_t, int64_t, const float*, const int32_t*, float*, float*);
template void CategoricalStats<double>(int64_t, int64_t, const double*, const int32_t*, double*, double*);
template void CategoricalBackward<float>(int64_t, int64_t, const float*, const int32_t*, const float*, const float*,
                                         float*);
template void CategoricalBackward<double>(int64_t, int64_t, const double*, const int32_t*, const double*,
                                          const double*, double*);
template int32_t SampleCategorical<float>(const float*, int64_t, Rng&);
template int32_t SampleCategorical<double>(const double*, int64_t, Rng&);
template int32_t ArgmaxCategorical<float>(const float*, int64_t);
template int32_t ArgmaxCategorical<double>(const double*, int64_t);

}  // namespace qs::nn

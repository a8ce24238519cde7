#include "common/nn/relu.h"

namespace qs::nn {

template <typename T>
void ReluForward(int64_t n, T* x) {
#pragma omp parallel for simd schedule(static) if (n > (1 << 16))
  for (int64_t i = 0; i < n; ++i) x[i] = x[i] > T(0) ? x[i] : T(0);
}

template <typename T>
void ReluBackward(int64_t n, const T* y, T* dy) {
#pragma omp parallel for simd schedule(static) if (n > (1 << 16))
  for (int64_t i = 0; i < n; ++i) dy[i] = y[i] > T(0) ? dy[i] : T(0);
}

namespace {
// x > 0 for a bf16 bit pattern: +0 < bits <= +inf; every negative value, -0 and NaN are not.
inline bool Bf16Positive(uint16_t bits) { return bits - 1u < 0x7F80u; }
}  // namespace

void ReluForward(int64_t n, Bf16* x) {
#pragma omp parallel for simd schedule(static) if (n > (1 << 16))
  for (int64_t i = 0; i < n; ++i) x[i].bits = Bf16Positive(x[i].bits) ? x[i].bits : uint16_t(0);
}

void ReluBackward(int64_t n, const Bf16* y, float* dy) {
#pragma omp parallel for simd schedule(static) if (n > (1 << 16))
  for (int64_t i = 0; i < n; ++i) dy[i] = Bf16Positive(y[i].bits) ? dy[i] : 0.0f;
}

template void ReluForward<float>(int64_t, float*);
template void ReluForward<double>(int64_t, double*);
template void ReluBackward<float>(int64_t, const float*, float*);
template void ReluBackward<double>(int64_t, const double*, double*);

}  // namespace qs::nn

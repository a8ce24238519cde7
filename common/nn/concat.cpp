#include "common/nn/concat.h"

#include <cstddef>
#include <numeric>

namespace qs::nn {

template <typename T>
void ConcatForward(int64_t n, const std::vector<const T*>& parts, const std::vector<int64_t>& widths, T* y) {
  const int64_t total = std::accumulate(widths.begin(), widths.end(), int64_t{0});
  for (int64_t i = 0; i < n; ++i) {
    T* dst = y + i * total;
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const T* src = parts[k] + i * widths[k];
      for (int64_t j = 0; j < widths[k]; ++j) dst[j] = src[j];
      dst += widths[k];
    }
  }
}

template <typename T>
void ConcatBackward(int64_t n, const std::vector<T*>& dparts, const std::vector<int64_t>& widths, const T* dy) {
  const int64_t total = std::accumulate(widths.begin(), widths.end(), int64_t{0});
  for (int64_t i = 0; i < n; ++i) {
    const T* src = dy + i * total;
    for (std::size_t k = 0; k < dparts.size(); ++k) {
      if (dparts[k]) {
        T* dst = dparts[k] + i * widths[k];
        for (int64_t j = 0; j < widths[k]; ++j) dst[j] += src[j];
      }
      src += widths[k];
    }
  }
}

template void ConcatForward<float>(int64_t, const std::vector<const float*>&, const std::vector<int64_t>&, float*);
template void ConcatForward<double>(int64_t, const std::vector<const double*>&, const std::vector<int64_t>&,
                                    double*);
template void ConcatBackward<float>(int64_t, const std::vector<float*>&, const std::vector<int64_t>&, const float*);
template void ConcatBackward<double>(int64_t, const std::vector<double*>&, const std::vector<int64_t>&,
                                     const double*);

}  // namespace qs::nn

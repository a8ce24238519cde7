#include "deploy/apps/export/fixed16.h"

#include <algorithm>
#include <cmath>

namespace qs::exporter {

Fixed16 ToFixed16(const float* w, int64_t rows, int64_t cols) {
  Fixed16 f;
  f.hi.resize(static_cast<size_t>(rows * cols));
  f.lo.resize(f.hi.size());
  f.scale.resize(static_cast<size_t>(rows));
  for (int64_t r = 0; r < rows; ++r) {
    float peak = 0;
    for (int64_t j = 0; j < cols; ++j) peak = std::max(peak, std::abs(w[r * cols + j]));
    const float scale = peak > 0 ? peak / kFixed16Max : 1.0f;
    f.scale[r] = scale;
    for (int64_t j = 0; j < cols; ++j) {
      const int64_t i = r * cols + j;
      const long q = std::clamp(std::lround(w[i] / scale), -static_cast<long>(kFixed16Max), static_cast<long>(kFixed16Max));
      // hi = floor((q + 128) / 256) keeps lo = q - 256 hi within int8's [-128, 127].
      const long hi = (q + 128 + 256 * 256) / 256 - 256;
      f.hi[i] = static_cast<int8_t>(hi);
      f.lo[i] = static_cast<int8_t>(q - 256 * hi);
    }
  }
  return f;
}

float Fixed16Value(const Fixed16& f, int64_t cols, int64_t r, int64_t j) {
  const int64_t i = r * cols + j;
  return f.scale[r] * static_cast<float>(256 * f.hi[i] + f.lo[i]);
}

}  // namespace qs::exporter

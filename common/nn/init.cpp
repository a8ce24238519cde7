#include "common/nn/init.h"

#include <Eigen/QR>

#include <cmath>

namespace qs::nn {

double StandardNormal(Rng& rng) {
  // 1 - U is in (0, 1], so the logarithm is finite.
  const double u1 = 1.0 - rng.Uniform();
  const double u2 = rng.Uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

template <typename T>
void OrthogonalInit(T* w, int64_t rows, int64_t cols, double gain, Rng& rng) {
  // Work on a tall matrix [m, n] with m >= n; transpose back at the end when rows < cols.
  const bool flip = rows < cols;
  const int64_t m = flip ? cols : rows;
  const int64_t n = flip ? rows : cols;
  Eigen::MatrixXd a(m, n);
  for (int64_t i = 0; i < m; ++i)
    for (int64_t j = 0; j < n; ++j) a(i, j) = StandardNormal(rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(m, n);  // thin Q [m, n]
  const Eigen::MatrixXd r = qr.matrixQR().topLeftCorner(n, n);
  for (int64_t j = 0; j < n; ++j)
    if (r(j, j) < 0) q.col(j) = -q.col(j);
  for (int64_t i = 0; i < rows; ++i)
    for (int64_t j = 0; j < cols; ++j) w[i * cols + j] = static_cast<T>(gain * (flip ? q(j, i) : q(i, j)));
}

template void OrthogonalInit<float>(float*, int64_t, int64_t, double, Rng&);
template void OrthogonalInit<double>(double*, int64_t, int64_t, double, Rng&);

}  // namespace qs::nn

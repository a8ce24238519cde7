#include "common/stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace qs::stats {

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }
double NormalSf(double z) { return 0.5 * std::erfc(z / std::sqrt(2.0)); }

MannWhitneyResult MannWhitneyU(const std::vector<double>& x, const std::vector<double>& y, Alternative alternative,
                               bool continuity) {
  if (x.empty() || y.empty()) throw std::invalid_argument("MannWhitneyU: both samples must be non-empty");
  const size_t n1 = x.size(), n2 = y.size(), n = n1 + n2;
  std::vector<double> all(x);
  all.insert(all.end(), y.begin(), y.end());
  for (double v : all) {
    if (std::isnan(v)) throw std::invalid_argument("MannWhitneyU: NaN in a sample");
  }
  // Average ranks (1-based) of the pooled sample; order by value, ties by index (a total order).
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return all[a] < all[b] || (all[a] == all[b] && a < b); });
  std::vector<double> rank(n);
  double tie_term = 0.0;  // sum over tie groups of t^3 - t
  for (size_t i = 0; i < n;) {
    size_t j = i + 1;
    while (j < n && all[order[j]] == all[order[i]]) ++j;
    const double avg = 0.5 * static_cast<double>(i + 1 + j);  // mean of ranks i+1 .. j
    for (size_t k = i; k < j; ++k) rank[order[k]] = avg;
    const double t = static_cast<double>(j - i);
    tie_term += t * t * t - t;
    i = j;
  }
  double r1 = 0.0;
  for (size_t i = 0; i < n1; ++i) r1 += rank[i];
  const double dn1 = static_cast<double>(n1), dn2 = static_cast<double>(n2), dn = static_cast<double>(n);
  const double u1 = r1 - dn1 * (dn1 + 1.0) / 2.0;
  const double u2 = dn1 * dn2 - u1;

  // SciPy's choice: the survival function of U1 for "greater", of U2 for "less" (by symmetry the
  // CDF of U1), twice that of max(U1, U2) for two-sided.
  double u = u1, factor = 1.0;
  if (alternative == Alternative::kLess) u = u2;
  if (alternative == Alternative::kTwoSided) u = std::max(u1, u2), factor = 2.0;
  const double mu = dn1 * dn2 / 2.0;
  const double var = dn1 * dn2 / 12.0 * ((dn + 1.0) - tie_term / (dn * (dn - 1.0)));
  double numerator = u - mu;
  if (continuity) numerator -= 0.5;
  MannWhitneyResult r;
  r.u = u1;
  if (var > 0.0) {
    r.z = numerator / std::sqrt(var);
  } else {
    // Every value tied: no evidence either way (SciPy gets z = -inf from -0.5 / 0).
    r.z = numerator > 0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
  }
  r.p = std::clamp(factor * NormalSf(r.z), 0.0, 1.0);
  return r;
}

double BinomialPmf(int k, int n, double p) {
  if (k < 0 || k > n) return 0.0;
  if (p == 0.0) return k == 0 ? 1.0 : 0.0;
  if (p == 1.0) return k == n ? 1.0 : 0.0;
  const double log_choose = std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0);
  return std::exp(log_choose + k * std::log(p) + (n - k) * std::log1p(-p));
}

double BinomialTest(int k, int n, double p, Alternative alternative) {
  if (n < 1) throw std::invalid_argument("BinomialTest: n = " + std::to_string(n) + " must be >= 1");
  if (k < 0 || k > n) throw std::invalid_argument("BinomialTest: k = " + std::to_string(k) + " must be in [0, n]");
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("BinomialTest: p must be in [0, 1]");
  // Sums of positive terms only (never 1 - CDF), so tiny tails keep their relative accuracy.
  auto sum = [&](int lo, int hi) {
    double s = 0.0;
    for (int i = lo; i <= hi; ++i) s += BinomialPmf(i, n, p);
    return s;
  };
  double pval = 1.0;
  switch (alternative) {
    case Alternative::kLess: pval = sum(0, k); break;
    case Alternative::kGreater: pval = sum(k, n); break;
    case Alternative::kTwoSided: {
      if (k == p * n) return 1.0;
      const double threshold = BinomialPmf(k, n, p) * (1.0 + 1e-7);
      pval = 0.0;
      for (int i = 0; i <= n; ++i) {
        const double pi = BinomialPmf(i, n, p);
        if (pi <= threshold) pval += pi;
      }
      break;
    }
  }
  return std::min(1.0, pval);
}

}  // namespace qs::stats

// Significance tests of the thesis's evaluation (§5.1, appendix C), matching SciPy.
//
//   MannWhitneyU(x, y, Alternative::kGreater)  == scipy.stats.mannwhitneyu(x, y,
//       alternative="greater", method="asymptotic", use_continuity=True)
//   BinomialTest(k, n, p, Alternative::kLess)  == scipy.stats.binomtest(k, n, p, "less").pvalue
//
// Mann–Whitney U uses the normal approximation of appendix C with the tie correction of the
// variance (ties are common here: invalid-action counts, steps to success). By default it applies
// SciPy's continuity correction (0.5 subtracted from U - mu before dividing, for every
// alternative), because the thesis's tables were almost certainly computed with SciPy's defaults;
// pass continuity = false for the plain formula of appendix C. All functions are pure and
// thread-safe; invalid arguments throw std::invalid_argument.
#pragma once

#include <vector>

namespace qs::stats {

// "greater": x is stochastically greater than y (MWU) / the success probability is greater than
// p (binomial); "less" the opposite; "two-sided" either.
enum class Alternative { kLess, kGreater, kTwoSided };

// Standard normal CDF Phi(z) and survival function 1 - Phi(z), accurate in both tails (erfc).
double NormalCdf(double z);
double NormalSf(double z);

struct MannWhitneyResult {
  double u = 0.0;  // U1 = R1 - n1 (n1 + 1) / 2, the statistic of x (what SciPy returns)
  double z = 0.0;  // the z-score the p-value came from (of U1, U2 or max(U1, U2) as SciPy picks)
  double p = 1.0;
};

// x and y must both be non-empty and free of NaN. When every value is tied the variance is 0 and
// p = 1 (SciPy's limit: z = -inf).
MannWhitneyResult MannWhitneyU(const std::vector<double>& x, const std::vector<double>& y, Alternative alternative,
                               bool continuity = true);

// Exact binomial test of k successes in n trials against success probability p (0 <= p <= 1,
// 0 <= k <= n, n >= 1). Two-sided sums the probabilities of every outcome no more likely than k
// (with SciPy's relative tolerance 1e-7), as scipy.stats.binomtest does.
double BinomialTest(int k, int n, double p, Alternative alternative);

// P(X = k) for X ~ Binomial(n, p), computed in log space.
double BinomialPmf(int k, int n, double p);

}  // namespace qs::stats

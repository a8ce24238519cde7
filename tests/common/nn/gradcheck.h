// Finite-difference gradient checks in double precision (the llm.c pattern, but failing loudly).
//
// The function under test is evaluated with central differences, f'(x) ≈ (f(x+h) - f(x-h)) / 2h,
// at chosen coordinates of a parameter or input buffer, and compared with the analytic gradient
// the backward produced. Relative error |a - n| / max(|a|, |n|, floor): in double with h = 1e-5
// a correct backward gives 1e-10 .. 1e-6 (rounding in f); a wrong index or a missing term ~1.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "common/random.h"

namespace qs::testing {

struct GradCheckResult {
  double max_rel_error = 0;
  int64_t worst_index = -1;
  double worst_analytic = 0, worst_numeric = 0;
  int64_t checked = 0;
  int64_t nonzero = 0;  // coordinates whose numeric gradient is not ~0 (to catch vacuous checks)
};

// x: the buffer f reads (perturbed in place and restored). analytic [x.size()]. indices: the
// coordinates to check (all when empty). The denominator's floor is 1e-3 of the largest analytic
// gradient checked: entries a thousand times smaller than the tensor's largest are compared in
// absolute terms, since the differences of f carry rounding noise ~1e-16 |f| / h.
inline GradCheckResult CheckGradient(double* x, int64_t n, const double* analytic, const std::function<double()>& f,
                                     std::vector<int64_t> indices = {}, double h = 1e-5) {
  if (indices.empty())
    for (int64_t i = 0; i < n; ++i) indices.push_back(i);
  double floor = 1e-12;
  for (int64_t i : indices) floor = std::max(floor, 1e-3 * std::abs(analytic[i]));
  GradCheckResult r;
  for (int64_t i : indices) {
    const double saved = x[i];
    x[i] = saved + h;
    const double fp = f();
    x[i] = saved - h;
    const double fm = f();
    x[i] = saved;
    const double num = (fp - fm) / (2 * h);
    const double a = analytic[i];
    const double rel = std::abs(a - num) / std::max({std::abs(a), std::abs(num), floor});
    if (std::abs(num) > 1e-8) ++r.nonzero;
    ++r.checked;
    if (rel > r.max_rel_error) {
      r.max_rel_error = rel;
      r.worst_index = i;
      r.worst_analytic = a;
      r.worst_numeric = num;
    }
  }
  return r;
}

inline ::testing::AssertionResult GradientMatches(const std::string& what, const GradCheckResult& r,
                                                  double tolerance = 1e-5) {
  if (r.checked == 0) return ::testing::AssertionFailure() << what << ": nothing checked";
  if (r.max_rel_error <= tolerance) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << what << ": relative error " << r.max_rel_error << " at index "
                                       << r.worst_index << " (analytic " << r.worst_analytic << ", numeric "
                                       << r.worst_numeric << "), tolerance " << tolerance;
}

inline std::vector<double> RandomVector(int64_t n, Rng& rng, double lo = -1, double hi = 1) {
  std::vector<double> v(static_cast<size_t>(n));
  for (auto& x : v) x = rng.Uniform(lo, hi);
  return v;
}

inline double Dot(const std::vector<double>& a, const double* b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

}  // namespace qs::testing

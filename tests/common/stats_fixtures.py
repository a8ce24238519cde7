#!/usr/bin/python3
"""Prints the SciPy reference values hard-coded in tests/common/stats_test.cpp.

Run with Debian's python3 (python3-scipy): /usr/bin/python3 tests/common/stats_fixtures.py
The samples are defined by formulas that stats_test.cpp repeats exactly.
"""
import math
import scipy
from scipy.stats import mannwhitneyu, binomtest, norm

def tied_a(n): return [float(((i * 7919) % 1000) // 50) for i in range(n)]
def tied_b(n): return [float(((i * 104729 + 13) % 1000) // 45) for i in range(n)]
def zeros_a(n): return [float(max(0, (i * 37) % 23 - 17)) for i in range(n)]
def zeros_b(n): return [float(max(0, (i * 53) % 19 - 12)) for i in range(n)]
def cont_a(n): return [0.3 + 0.2 * math.sin(1.3 * i + 0.1) for i in range(n)]
def cont_b(n): return [0.35 + 0.25 * math.sin(0.7 * i + 2.0) for i in range(n)]

print("# scipy", scipy.__version__)
cases = [("tied", tied_a(200), tied_b(200)), ("zeros", zeros_a(200), zeros_b(200)),
         ("cont", cont_a(58), cont_b(198)), ("small", [1.0, 2.0, 3.0], [4.0, 5.0, 6.0])]
for name, x, y in cases:
    for alt in ("greater", "less", "two-sided"):
        for cont in (True, False):
            r = mannwhitneyu(x, y, alternative=alt, method="asymptotic", use_continuity=cont)
            print(f'{{"{name}", "{alt}", {str(cont).lower()}, {r.statistic!r}, {r.pvalue!r}}},')
for k, n, p in [(194, 200, 0.97), (166, 200, 0.97), (3, 10, 0.5), (7, 20, 0.2), (58, 200, 0.99),
                (0, 200, 0.29), (200, 200, 0.5), (1, 2, 0.5), (32, 200, 0.97)]:
    for alt in ("less", "greater", "two-sided"):
        print(f'{{{k}, {n}, {p!r}, "{alt}", {binomtest(k, n, p, alternative=alt).pvalue!r}}},')
for z in (0.0, 1.0, 1.959963984540054, -3.0, -8.0, 8.0, 37.0):
    print(f'{{{z!r}, {norm.cdf(z)!r}, {norm.sf(z)!r}}},')

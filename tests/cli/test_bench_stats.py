#!/usr/bin/python3
"""The benchmark scripts' round-by-round speed-up (sandfish_tools.paired_ratio).

- The interval's order statistic k is the largest whose sign-test coverage,
  1 - 2 P(X < k) for X ~ Binomial(n, 1/2), is at least 95 %, summed here
  term by term from the binomial's recurrence (not math.comb), n = 6..40;
  below 6 rounds no interval is given.
- On known ratios (n = 10: the 2nd smallest and 2nd largest bound the
  median) the interval is read off the sorted list.
- Coverage by simulation: timings with a lognormal round-to-round drift of
  15 % and no change between the builds; the interval holds 1 in at least
  95 % of 4,000 trials (the exact coverage at n = 12 is 96.1 %), and a
  true 10 % speed-up (5 % noise on top) is resolved, the interval excluding
  1, in at least 90 %.

    /usr/bin/python3 tests/cli/test_bench_stats.py SRC
"""
import os
import random
import sys

sys.path.insert(0, os.path.join(sys.argv[1], "scripts"))
import sandfish_tools as sf  # noqa: E402


def check(cond, what):
    if not cond:
        sys.exit(f"FAIL: {what}")
    print(f"ok: {what}")


def binomial_cdf_below(n, k):
    """P(X < k), X ~ Binomial(n, 1/2), by the recurrence C(n, j+1) = C(n, j) (n-j)/(j+1)."""
    c, total = 1.0, 0.0
    for j in range(k):
        total += c
        c = c * (n - j) / (j + 1)
    return total / 2.0**n


for n in range(1, 6):
    _, lo, hi, m = sf.paired_ratio([1.0] * n, [1.0 + 0.01 * i for i in range(n)])
    check(lo is None and hi is None and m == n, f"n = {n}: no interval")
for n in range(6, 41):
    b = [1.0 + 0.001 * i for i in range(n)]
    random.Random(n).shuffle(b)  # distinct, unsorted
    _, lo, hi, _ = sf.paired_ratio([1.0] * n, b)
    r = sorted(b)
    k = r.index(lo) + 1
    check(hi == r[n - k], f"n = {n}: the interval is symmetric in rank (k = {k})")
    check(1 - 2 * binomial_cdf_below(n, k) >= 0.95 > 1 - 2 * binomial_cdf_below(n, k + 1),
          f"n = {n}: k = {k} is the largest rank with coverage >= 95 %")

m, lo, hi, n = sf.paired_ratio([2.0] * 10, [2.0 * x for x in
                                             (1.05, 0.97, 1.10, 1.01, 0.99, 1.03, 1.08, 1.02, 0.95, 1.04)])
check(abs(m - 1.025) < 1e-12 and abs(lo - 0.97) < 1e-12 and abs(hi - 1.08) < 1e-12,
      f"n = 10: median 1.025 in [0.97, 1.08] (got {m:.3f} [{lo:.3f}, {hi:.3f}])")

rng = random.Random(20261221)
trials, held, resolved = 4000, 0, 0
for _ in range(trials):
    a = [rng.lognormvariate(0, 0.15) for _ in range(12)]
    same = [x * rng.lognormvariate(0, 0.15) for x in a]
    _, lo, hi, _ = sf.paired_ratio(a, same)
    held += lo <= 1 <= hi
    faster = [x * 0.9 * rng.lognormvariate(0, 0.05) for x in a]
    _, lo, hi, _ = sf.paired_ratio(a, faster)
    resolved += hi < 1
check(held / trials >= 0.95, f"no change: the interval holds 1 in {held / trials:.1%} of trials")
check(resolved / trials >= 0.9, f"a 10 % speed-up is resolved in {resolved / trials:.1%} of trials")
print(sf.ratio_text([1.0] * 8, [0.9, 0.93, 0.88, 0.91, 0.95, 0.9, 0.92, 0.89]))

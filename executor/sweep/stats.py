"""Statistics of sweeps, from ``scipy.stats``: Wilson intervals, the exact McNemar test, Fisher / Barnard.

* :func:`wilson` — the Wilson score interval of a binomial rate (``binomtest(...).proportion_ci``): good
  coverage at small n and at rates near 0 or 1, where the normal ("Wald") interval collapses.
* :func:`mcnemar_exact` — two methods run on the same seeds: only the discordant seeds (one succeeded,
  the other not) carry information; under "no difference" each discordant seed is a fair coin, so the
  two-sided exact binomial p-value of ``b`` of ``b + c``.
* :func:`two_rates` — two independent samples (two sweeps, e.g. two versions): Fisher's exact test on
  the 2×2 table, or Barnard's (unconditional: more power at the same level, slower).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

TESTS = ("fisher", "barnard")


@dataclass(frozen=True)
class Interval:
    low: float
    high: float


def wilson(successes: int, n: int, confidence: float = 0.95) -> Interval:
    """Wilson score interval of ``successes`` / ``n`` (NaN bounds when ``n`` is 0)."""
    from scipy.stats import binomtest  # heavy (about 1 s of imports): loaded by the report alone

    if n == 0:
        return Interval(math.nan, math.nan)
    if not 0 <= successes <= n:
        raise ValueError(f"successes {successes} not in [0, {n}]")
    ci = binomtest(successes, n).proportion_ci(confidence_level=confidence, method="wilson")
    return Interval(float(ci.low), float(ci.high))


def mcnemar_exact(a_only: int, b_only: int) -> float:
    """Two-sided exact McNemar p-value from the discordant pair counts (1.0 when there are none)."""
    from scipy.stats import binomtest  # heavy (about 1 s of imports): loaded by the report alone

    n = a_only + b_only
    if n == 0:
        return 1.0
    return float(binomtest(a_only, n, 0.5, alternative="two-sided").pvalue)


def two_rates(k_a: int, n_a: int, k_b: int, n_b: int, test: str = "fisher") -> float:
    """Two-sided p-value that ``k_a / n_a`` and ``k_b / n_b`` are the same rate (1.0 if a side is
    empty or the rows are identical)."""
    from scipy.stats import barnard_exact, fisher_exact  # heavy: loaded by the report alone

    if test not in TESTS:
        raise ValueError(f"unknown test {test!r} (expected one of {', '.join(TESTS)})")
    if n_a == 0 or n_b == 0:
        return 1.0
    table = [[k_a, n_a - k_a], [k_b, n_b - k_b]]
    if (k_a == 0 and k_b == 0) or (k_a == n_a and k_b == n_b):
        return 1.0  # one column is empty: the tests are undefined, and nothing differs
    if test == "fisher":
        return float(fisher_exact(table, alternative="two-sided").pvalue)
    return float(barnard_exact(table, alternative="two-sided").pvalue)

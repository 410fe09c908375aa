"""Sweep statistics against hand computations (no simulation: fast)."""

from __future__ import annotations

import math

import pytest

from executor.sweep import parse_seeds, predicted_success
from executor.sweep.stats import mcnemar_exact, two_rates, wilson
from foon.errors import FoonError

Z = 1.959963984540054  # the 97.5 % normal quantile


def hand_wilson(k: int, n: int) -> tuple[float, float]:
    """Wilson (1927): (k + z²/2) / (n + z²) ± z / (n + z²) · sqrt(k (n - k) / n + z² / 4)."""
    center = (k + Z * Z / 2) / (n + Z * Z)
    half = Z / (n + Z * Z) * math.sqrt(k * (n - k) / n + Z * Z / 4)
    return center - half, center + half


@pytest.mark.parametrize(("k", "n"), [(0, 5), (3, 4), (4, 4), (17, 50), (50, 50), (1, 1)])
def test_wilson_matches_the_formula(k: int, n: int) -> None:
    ci = wilson(k, n)
    lo, hi = hand_wilson(k, n)
    assert ci.low == pytest.approx(max(0.0, lo), abs=1e-12)
    assert ci.high == pytest.approx(min(1.0, hi), abs=1e-12)


def test_wilson_of_nothing_is_nan() -> None:
    ci = wilson(0, 0)
    assert math.isnan(ci.low) and math.isnan(ci.high)


def test_mcnemar_exact_is_the_two_sided_binomial_of_the_discordant_pairs() -> None:
    # b = 1, c = 6: p = 2 * (C(7,0) + C(7,1)) / 2^7 = 16 / 128
    assert mcnemar_exact(1, 6) == pytest.approx(16 / 128)
    assert mcnemar_exact(6, 1) == pytest.approx(16 / 128)
    assert mcnemar_exact(0, 0) == 1.0
    assert mcnemar_exact(3, 3) == pytest.approx(1.0)
    # b = 0, c = 10: 2 / 2^10
    assert mcnemar_exact(0, 10) == pytest.approx(2 / 1024)


def test_fisher_matches_the_hypergeometric_sum() -> None:
    # 6/6 vs 0/6: the only table as extreme in each direction, each with probability 1 / C(12, 6)
    assert two_rates(6, 6, 0, 6) == pytest.approx(2 / math.comb(12, 6))
    assert two_rates(3, 6, 3, 6) == pytest.approx(1.0)
    assert two_rates(0, 6, 0, 6) == 1.0  # nothing succeeded on either side: no difference
    assert two_rates(5, 6, 0, 0) == 1.0  # an empty side
    b = two_rates(6, 6, 0, 6, "barnard")
    assert 0 < b <= two_rates(6, 6, 0, 6)  # Barnard is at least as powerful here
    with pytest.raises(ValueError):
        two_rates(1, 2, 1, 2, "t-test")


def test_predicted_success_is_the_product_of_the_rates() -> None:
    table = {"pour": 0.9, "slice": 0.6}
    assert predicted_success(["pour", "slice", "Pour*"], table, 0.5) == pytest.approx(0.9 * 0.6 * 0.9)
    assert predicted_success(["stir"], table, 0.5) == 0.5  # not in the table: the default rate
    assert predicted_success(["slice"], table, 0.5, attempts=3) == pytest.approx(1 - 0.4**3)


def test_seed_lists() -> None:
    assert parse_seeds("0-3") == (0, 1, 2, 3)
    assert parse_seeds("5, 0-1,9") == (5, 0, 1, 9)
    for bad in ("", "a", "3-1", "0-2,2", "-1", "0-99999999"):
        with pytest.raises(FoonError):
            parse_seeds(bad)

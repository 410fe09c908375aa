"""Perturbation scale per motion: the ``sigma`` (m) of the attempt's errors that makes a motion's
simulated success rate match the motion table's rate.

:mod:`executor.motion.calibration_table` (made by ``benchmarks/calibrate.py``, which also measures the
residuals on the course goals) holds, per family, the measured success rate ``P(sigma)`` of the
family's primitive on sampled course units at a grid of error scales (Monte Carlo over seeded
perturbations, made non-increasing). ``sigma_for`` inverts it by linear interpolation for the motion's
table rate: a rate at or above ``P(0)`` gets no perturbation, a rate below the curve's end gets its
last scale. A family with no curve (symbolic) gets none. ``SCALE`` (second stage, fitted on the course
goals' residuals: a family whose course units fail more often unperturbed than the sampled ones needs a
smaller error to meet its rates) multiplies the result.
"""

from __future__ import annotations

import itertools
from functools import lru_cache

from executor.motion.calibration_table import CURVES, SCALE


@lru_cache(maxsize=4096)
def sigma_for(family: str, motion: str, rate: float) -> float:
    """The error scale (m) for ``motion`` of ``family`` at the table's ``rate``."""
    return _invert(family, rate) * SCALE.get(family, 1.0)


def _invert(family: str, rate: float) -> float:
    curve = CURVES.get(family)
    if not curve or rate >= curve[0][1]:
        return 0.0
    for (s0, p0), (s1, p1) in itertools.pairwise(curve):
        if p1 <= rate <= p0:
            return s0 if p0 == p1 else s0 + (s1 - s0) * (p0 - rate) / (p0 - p1)
    return curve[-1][0]

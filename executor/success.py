"""The success model: does an attempt succeed?

``sampled`` (the default): an attempt succeeds when a uniform draw is below the motion's success rate
AND the primitive's physical check passed. The draw comes from ``numpy.random.Generator(PCG64)`` seeded
with ``SeedSequence([seed, fu_index, attempt])``, so each draw depends only on the run seed, the FU's
position in the run and the attempt number: a run is reproducible, and changing one FU's outcome does
not shift the draws of the others. ``always``: physics only (for regression runs).

Rates are looked up by ``motion_base`` (trailing ``*`` dropped, lower case); a motion absent from the
table gets ``default_rate`` (see ``executor.runner.RunConfig``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from foon.errors import FoonError
from foon.model import motion_base

MODES = ("sampled", "always")


@dataclass(frozen=True)
class Decision:
    rate: float
    draw: float | None
    sampled_ok: bool
    ok: bool
    why: str


def draw(seed: int, index: int, attempt: int) -> float:
    """The uniform draw in [0, 1) for attempt ``attempt`` of the run's FU ``index``."""
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence([seed, index, attempt])))
    return float(rng.random())


@dataclass(frozen=True)
class SuccessModel:
    mode: str
    motions: Mapping[str, float]
    default_rate: float
    seed: int

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise FoonError(f"unknown success mode {self.mode!r} (expected one of {', '.join(MODES)})")
        if self.seed < 0:
            raise FoonError(f"seed must be a non-negative integer, got {self.seed}")
        if not 0.0 <= self.default_rate <= 1.0:
            raise FoonError(f"default rate must be in [0, 1], got {self.default_rate}")

    def rate(self, motion: str) -> float:
        return float(self.motions.get(motion_base(motion), self.default_rate))

    def known(self, motion: str) -> bool:
        return motion_base(motion) in self.motions

    def decide(self, motion: str, index: int, attempt: int, physical_ok: bool, physical_why: str) -> Decision:
        rate = self.rate(motion)
        if self.mode == "always":
            return Decision(rate, None, True, physical_ok, physical_why)
        x = draw(self.seed, index, attempt)
        sampled_ok = x < rate
        cmp = f"draw {x:.3f} {'<' if sampled_ok else '>='} rate {rate:.2f}"
        return Decision(rate, x, sampled_ok, sampled_ok and physical_ok, f"{cmp}; {physical_why}")

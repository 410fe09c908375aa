"""The success model: does an attempt succeed?

``physical`` (the default): the simulation decides. Before each attempt the driver gets a seeded
physical perturbation (:mod:`executor.motion.perturb`: aim, grasp and tilt errors) whose scale is the
motion's calibrated ``sigma`` (:mod:`executor.motion.calibration`: chosen so that the simulated success
rate of the motion matches the motion table's rate); the attempt succeeds when the primitive's measured
check passes. No random draw decides anything, and ``FUAttempt.draw`` is None.

``sampled``: an attempt succeeds when a uniform draw is below the motion's success rate AND the
primitive's physical check (run unperturbed) passed. The draw comes from ``numpy.random.Generator(PCG64)``
seeded with ``SeedSequence([seed, unit key, occurrence, attempt, 0])``: the unit key is a digest of the
unit as written and the occurrence counts earlier runs of the same unit in the run, so the same FU gets
the same draw in two plans at the same seed (paired comparisons), whatever its position.

``always``: physics only, unperturbed (for regression runs).

A symbolic unit (no physical effect modelled) succeeds in every mode without a draw. Rates are looked up
by ``motion_base`` (trailing ``*`` dropped, lower case); a motion absent from the table gets
``default_rate`` (see ``executor.run_loop.RunConfig``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from executor.motion.calibration import sigma_for
from executor.motion.perturb import Noise, draw_noise, rng_for
from foon.errors import FoonError
from foon.model import motion_base

MODES = ("physical", "sampled", "always")


@dataclass(frozen=True)
class Decision:
    rate: float
    draw: float | None
    sampled_ok: bool
    ok: bool
    why: str


def draw(seed: int, key: int, occurrence: int, attempt: int) -> float:
    """The uniform draw in [0, 1) of an attempt of the unit with identity ``key`` (sampled mode)."""
    return float(rng_for(seed, key, occurrence, attempt, 0).random())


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

    def noise(self, motion: str, family: str, key: int, occurrence: int, attempt: int) -> Noise:
        """The physical perturbation of an attempt (none outside physical mode)."""
        if self.mode != "physical":
            return Noise()
        sigma = sigma_for(family, motion_base(motion), self.rate(motion))
        return draw_noise(sigma, rng_for(self.seed, key, occurrence, attempt, 1))

    def decide(
        self,
        motion: str,
        key: int,
        occurrence: int,
        attempt: int,
        physical_ok: bool,
        physical_why: str,
        symbolic: bool = False,
    ) -> Decision:
        rate = self.rate(motion)
        if self.mode in ("always", "physical") or symbolic:
            return Decision(rate, None, True, physical_ok, physical_why)
        x = draw(self.seed, key, occurrence, attempt)
        sampled_ok = x < rate
        cmp = f"draw {x:.3f} {'<' if sampled_ok else '>='} rate {rate:.2f}"
        return Decision(rate, x, sampled_ok, sampled_ok and physical_ok, f"{cmp}; {physical_why}")

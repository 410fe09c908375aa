"""Seeded physical perturbations of an attempt: the errors a real robot makes, entering the simulation.

``Noise`` holds the attempt's aim error (m, in x and y: where the primitive puts the gripper relative to
where it means to), grasp error (the approach point of every grasp), the tilt error of a pour (rad)
and the power error of an appliance (relative: the heat it delivers is ``1 + power`` times nominal,
integrated by the heating model of :mod:`executor.motion.appliance`).
They are drawn from ``numpy.random.Generator(PCG64)`` seeded with the run seed, the FU's identity (a
digest of the unit as written), its occurrence in the run and the attempt number — so the same FU gets
the same perturbation in two plans at the same seed — and scaled by the motion's ``sigma`` from the
calibration table (:mod:`executor.motion.calibration`). No draw decides an outcome: the simulation does.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np

from foon.model import FunctionalUnit

GRASP_SHARE = 0.5  # the grasp error is this share of the aim error's scale
TILT_PER_M = 4.0  # rad of pour tilt error per metre of aim scale
POWER_PER_M = 8.0  # relative appliance power error per metre of aim scale (sigma 5 cm: 40 %)


@dataclass(frozen=True)
class Noise:
    aim: tuple[float, float] = (0.0, 0.0)
    grasp: tuple[float, float] = (0.0, 0.0)
    tilt: float = 0.0
    sigma: float = 0.0
    power: float = 0.0

    @property
    def aim_error(self) -> float:
        return float(np.hypot(*self.aim))

    def describe(self) -> str:
        return (
            f"aim off by {100 * self.aim_error:.1f} cm, grasp off by "
            f"{100 * float(np.hypot(*self.grasp)):.1f} cm, appliance power {self.power:+.0%} "
            f"(scale {100 * self.sigma:.1f} cm)"
        )


def unit_key(unit: FunctionalUnit) -> int:
    """A stable 64-bit identity of a unit: the digest of its written form."""
    return int.from_bytes(hashlib.sha256(unit.describe().encode()).digest()[:8], "little")


def rng_for(seed: int, key: int, occurrence: int, attempt: int, stream: int) -> np.random.Generator:
    """The generator of one attempt; ``stream`` separates the physical noise (1) from sampled draws (0)."""
    return np.random.Generator(
        np.random.PCG64(np.random.SeedSequence([seed, key, occurrence, attempt, stream]))
    )


def draw_noise(sigma: float, rng: np.random.Generator) -> Noise:
    """An isotropic Gaussian aim error of scale ``sigma`` (m) per axis, the grasp, tilt and power errors
    with it."""
    a = rng.normal(0.0, 1.0, 2) * sigma
    g = rng.normal(0.0, 1.0, 2) * sigma * GRASP_SHARE
    t = float(rng.normal(0.0, 1.0)) * sigma * TILT_PER_M
    p = float(rng.normal(0.0, 1.0)) * sigma * POWER_PER_M  # drawn last: the other errors keep their values
    return Noise((float(a[0]), float(a[1])), (float(g[0]), float(g[1])), t, sigma, p)

"""Pose sampling during a run: every body's pose at a fixed rate in simulated time, as PoseBatch events."""

from __future__ import annotations

import numpy as np

from executor.events import (
    PoseBatch,
)
from executor.motion.driver import Driver
from executor.scene import Scene


class PoseSampler:
    """Samples body poses every ``every`` steps into buffers; ``flush`` turns them into a PoseBatch."""

    def __init__(self, scene: Scene, every: int) -> None:
        self.ids = scene.pose_bodies
        self.every = every
        self.ns: list[int] = []
        self.steps: list[int] = []
        self.pos: list[np.ndarray] = []
        self.quat: list[np.ndarray] = []

    def __call__(self, drv: Driver) -> None:
        if drv.step % self.every:
            return
        d = drv.d
        self.ns.append(drv.sim_ns)
        self.steps.append(drv.step)
        self.pos.append(d.xpos[self.ids].copy())
        self.quat.append(d.xquat[self.ids][:, [1, 2, 3, 0]].copy())  # wxyz -> xyzw

    def flush(self) -> PoseBatch | None:
        if not self.ns:
            return None
        batch = PoseBatch(
            sim_ns=np.array(self.ns, dtype=np.int64),
            steps=np.array(self.steps, dtype=np.int64),
            positions=np.stack(self.pos),
            quats_xyzw=np.stack(self.quat),
        )
        self.ns, self.steps, self.pos, self.quat = [], [], [], []
        return batch

"""Pose sampling during a run: every body's pose at a fixed rate in simulated time, as PoseBatch events."""

from __future__ import annotations

import numpy as np

from executor.events import (
    PoseBatch,
)
from executor.motion.driver import Driver
from executor.scene import Scene


class PoseSampler:
    """Samples body poses every ``every`` steps into buffers; ``flush`` turns them into a PoseBatch.

    A driver observer with an ``every`` attribute: the driver calls it only at the steps it samples.
    A sample is two plain copies of MuJoCo's arrays (a slice when the sampled bodies are consecutive
    ids, as the builder makes them); the quaternions are reordered to xyzw once a batch, at ``flush``."""

    def __init__(self, scene: Scene, every: int) -> None:
        self.ids = scene.pose_bodies
        ids = np.asarray(self.ids)
        consecutive = len(ids) > 0 and bool(np.array_equal(ids, np.arange(ids[0], ids[0] + len(ids))))
        self._rows: slice | np.ndarray = slice(int(ids[0]), int(ids[0]) + len(ids)) if consecutive else ids
        self.every = every
        self.ns: list[int] = []
        self.steps: list[int] = []
        self.pos: list[np.ndarray] = []
        self.quat: list[np.ndarray] = []  # wxyz, as MuJoCo holds them

    def __call__(self, drv: Driver) -> None:
        step = drv.step
        if step % self.every:
            return
        d, rows = drv.d, self._rows
        self.ns.append(step * drv.dt_ns)
        self.steps.append(step)
        self.pos.append(d.xpos[rows].copy())
        self.quat.append(d.xquat[rows].copy())

    def flush(self) -> PoseBatch | None:
        if not self.ns:
            return None
        batch = PoseBatch(
            sim_ns=np.array(self.ns, dtype=np.int64),
            steps=np.array(self.steps, dtype=np.int64),
            positions=np.stack(self.pos),
            quats_xyzw=np.ascontiguousarray(np.stack(self.quat)[:, :, [1, 2, 3, 0]]),  # wxyz -> xyzw
        )
        self.ns, self.steps, self.pos, self.quat = [], [], [], []
        return batch

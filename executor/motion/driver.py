"""The gripper driver: steps the simulation while moving the mocap gripper along minimum-jerk segments,
grasps through weld equalities, and answers geometric questions about the scene's bodies.

A driver carries the attempt's seeded physical perturbation (:class:`executor.motion.perturb.Noise`):
every aimed point (:meth:`Driver.aim`) and every grasp approach is offset by it, so the perturbation
enters the simulation as a commanded position error, and the outcome is what the physics makes of it.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable

import mujoco
import numpy as np

from executor.motion.checks import GRASP_TOL
from executor.motion.perturb import Noise
from executor.scene.kinds import APPLIANCE
from executor.scene.model import Scene, SceneObject

SPEED = 0.6  # m/s average speed of a travel segment
ANG_SPEED = 2.5  # rad/s
MIN_T = 0.12  # s, shortest segment
TRAVEL_Z = 0.42  # gripper height while travelling
REAIM = 0.001  # m: a grasp site that moved more than this while the gripper travelled is aimed at anew

NEVER = 1 << 62  # a step no run reaches

Monitor = Callable[[], None]


class Driver:
    """Steps the simulation while moving the mocap gripper. ``observers`` run after a step: one with
    an ``every`` attribute (steps) at the steps that are multiples of it, any other after every step."""

    def __init__(self, scene: Scene, observers: Iterable[Callable[[Driver], None]] = ()) -> None:
        self.scene = scene
        self.m = scene.model
        self.d = scene.data
        self.step = 0
        self.dt_ns = round(self.m.opt.timestep * 1e9)
        self.observers = list(observers)
        self.noise = Noise()
        self.temps: dict[str, float] = {}  # label -> temperature (°C) of the heating model
        self.last_grasp_miss = 0.0  # m: how far the gripper was from the grasp point at the last grasp
        # eq, site, the site's saved pos, quat and sameframe flag, the held tree and its sleep policy
        self._held: tuple[int, int, np.ndarray, np.ndarray, int, int, int] | None = None

    @property
    def sim_ns(self) -> int:
        return self.step * self.dt_ns

    @property
    def pos(self) -> np.ndarray:
        return self.d.mocap_pos[self.scene.gripper_mocap].copy()

    @property
    def quat(self) -> np.ndarray:
        return self.d.mocap_quat[self.scene.gripper_mocap].copy()

    def advance(self, n: int, monitor: Monitor | None = None) -> None:
        """``n`` steps with the control held. Without a monitor, the steps between two observer calls
        are taken by one ``mj_step(nstep=k)`` (the same steps as ``k`` calls: MuJoCo loops in C)."""
        m, d = self.m, self.d
        end = self.step + n
        nxt = self._next_observed()
        if monitor is None:
            while self.step < end:
                k = min(end, nxt) - self.step
                mujoco.mj_step(m, d, nstep=k)
                self.step += k
                if self.step == nxt:
                    self._observe()
                    nxt = self._next_observed()
            return
        while self.step < end:
            mujoco.mj_step(m, d)
            self.step += 1
            monitor()
            if self.step == nxt:
                self._observe()
                nxt = self._next_observed()

    def dwell(self, seconds: float, monitor: Monitor | None = None) -> None:
        self.advance(max(1, round(seconds / self.m.opt.timestep)), monitor)

    def _next_observed(self) -> int:
        """The first step after this one at which an observer is due (one with an ``every`` attribute
        at its multiples of ``every``, any other at every step)."""
        if not self.observers:
            return NEVER
        return min((self.step // e + 1) * e for e in map(_every, self.observers))

    def _observe(self) -> None:
        for ob in self.observers:
            if self.step % _every(ob) == 0:
                ob(self)

    def move_to(
        self,
        pos: Iterable[float],
        quat: Iterable[float] | None = None,
        *,
        speed: float = SPEED,
        ang_speed: float = ANG_SPEED,
        monitor: Monitor | None = None,
    ) -> None:
        """Minimum-jerk segment from the current mocap pose to ``pos`` (and ``quat``, wxyz): the mocap
        set-point of every step, computed at once (:func:`min_jerk`), then one step after each."""
        p0, q0 = self.pos, self.quat
        p1 = np.asarray(list(pos), dtype=float)
        q1 = q0 if quat is None else _unit(np.asarray(list(quat), dtype=float))
        if float(np.dot(q0, q1)) < 0:
            q1 = -q1
        ang = 2 * math.acos(min(1.0, abs(float(np.dot(q0, q1)))))
        t = max(MIN_T, float(np.linalg.norm(p1 - p0)) / speed, ang / ang_speed)
        n = max(1, round(t / self.m.opt.timestep))
        ps, qs = min_jerk(p0, p1, q0, q1, n)
        mid = self.scene.gripper_mocap
        m, d = self.m, self.d
        mpos, mquat, step = d.mocap_pos, d.mocap_quat, mujoco.mj_step
        nxt = self._next_observed()
        for p, q in zip(ps, qs, strict=True):
            mpos[mid] = p
            mquat[mid] = q
            step(m, d)
            self.step += 1
            if monitor is not None:
                monitor()
            if self.step == nxt:
                self._observe()
                nxt = self._next_observed()

    def grasp(self, site: int, eq: int | None) -> bool:
        """Engage the weld ``eq`` if the gripper is within :data:`GRASP_TOL` of ``site``; True if engaged."""
        m, d = self.m, self.d
        if eq is None or self._held is not None:
            return False
        grip = d.site_xpos[self.scene.gripper_site]
        self.last_grasp_miss = float(np.linalg.norm(grip - d.site_xpos[site]))
        if self.last_grasp_miss > GRASP_TOL:
            return False
        body = m.site_bodyid[site]
        saved = (m.site_pos[site].copy(), m.site_quat[site].copy(), int(m.site_sameframe[site]))
        # the compiler marks a site aligned with its body "same frame" and then ignores site_quat:
        # clear the flag while the site carries the grasp's relative pose
        m.site_sameframe[site] = 0
        r = d.xmat[body].reshape(3, 3)
        m.site_pos[site] = r.T @ (grip - d.xpos[body])
        qinv = np.zeros(4)
        mujoco.mju_negQuat(qinv, d.xquat[body])
        rel = np.zeros(4)
        mujoco.mju_mulQuat(rel, qinv, self.quat)
        m.site_quat[site] = rel
        d.eq_active[eq] = 1
        tree = int(m.body_treeid[body])
        self._held = (eq, site, *saved, tree, int(m.tree_sleep_policy[tree]))
        # a held body is driven: its island (the held body and what rests in it) stays awake while it is
        # held, also when the gripper pauses (a tilted vessel whose contents trickle out slowly)
        m.tree_sleep_policy[tree] = mujoco.mjtSleepPolicy.mjSLEEP_NEVER
        return True

    def release(self) -> None:
        if self._held is None:
            return
        eq, site, pos, quat, sameframe, tree, policy = self._held
        self.d.eq_active[eq] = 0
        self.m.tree_sleep_policy[tree] = policy
        self.m.site_pos[site] = pos
        self.m.site_quat[site] = quat
        self.m.site_sameframe[site] = sameframe
        self._held = None

    @property
    def holding(self) -> bool:
        return self._held is not None

    # -- geometry helpers ----------------------------------------------------------------------
    def site_pos(self, so: SceneObject) -> np.ndarray:
        if so.body < 0:  # particles: their centroid
            return self.d.xpos[list(so.particles)].mean(axis=0)
        return self.d.site_xpos[so.site].copy()

    def centre(self, so: SceneObject) -> np.ndarray:
        """The body's origin (its centre), or the particles' centroid."""
        if so.body < 0:
            return self.d.xpos[list(so.particles)].mean(axis=0)
        return self.d.xpos[so.body].copy()

    def top_z(self, so: SceneObject) -> float:
        """Highest point of ``so`` now (geom sizes included: a cut piece is flatter)."""
        m, d = self.m, self.d
        if so.body < 0:
            return float(self.matter_box(so)[1][2])
        return max(
            float(d.geom_xpos[g][2] + abs(d.geom_xmat[g].reshape(3, 3)[2]) @ m.geom_size[g]) for g in so.geoms
        )

    def local(self, so: SceneObject, p: np.ndarray) -> np.ndarray:
        r = self.d.xmat[so.body].reshape(3, 3)
        return r.T @ (np.asarray(p) - self.d.xpos[so.body])

    def _footprint(self, so: SceneObject, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``p`` in ``so``'s frame and ``so``'s half widths (inner x, y and height), both ordered with
        the axis that points up last. A vessel keeps its own frame (upside down it holds nothing); a
        food may lie on any face (a cube of dough turned over when put on its board: what is set on it
        lies on its top, which is its local -z)."""
        local = self.local(so, p)
        ix, iy = so.inner
        half = np.array([ix, iy, so.spec.size[2]])
        if so.vessel or so.kind == APPLIANCE or so.body < 0:
            return local, half
        r = self.d.xmat[so.body].reshape(3, 3)
        up = int(np.argmax(np.abs(r[2])))
        axes = [a for a in range(3) if a != up] + [up]
        sizes = np.asarray(so.spec.size)
        local = local[axes] * np.array([1.0, 1.0, math.copysign(1.0, float(r[2, up]))])
        return local, sizes[axes]

    def matter_box(self, so: SceneObject) -> tuple[np.ndarray, np.ndarray]:
        """The world box (lowest and highest corner) round a material's particles or pieces as they lie
        now, each geom with its extent (a particle's radius, a piece's rotated half sizes)."""
        m, d = self.m, self.d
        geoms = list(so.particle_geoms)
        sizes = m.geom_size[geoms]
        half = np.einsum("gij,gj->gi", np.abs(d.geom_xmat[geoms].reshape(-1, 3, 3)), sizes)
        sphere = m.geom_type[geoms] == mujoco.mjtGeom.mjGEOM_SPHERE
        half[sphere] = sizes[sphere][:, :1]
        pos = d.geom_xpos[geoms]
        return (pos - half).min(axis=0), (pos + half).max(axis=0)

    def inside(self, so: SceneObject, p: np.ndarray, above: float = 0.0) -> bool:
        """Is point ``p`` within ``so``'s inner footprint, between its bottom and its top plus ``above``?
        For a material (particles, a cut object's pieces): over the box round them, up to their top."""
        if so.body < 0 and so.particles:
            lo, hi = self.matter_box(so)
            over = bool(np.all(lo[:2] <= p[:2]) and np.all(p[:2] <= hi[:2]))
            return over and lo[2] <= p[2] <= hi[2] + above
        (lx, ly, lz), (ix, iy, hz) = self._footprint(so, p)
        return abs(lx) <= ix and abs(ly) <= iy and -hz <= lz <= hz + above

    def outside_by(self, so: SceneObject, p: np.ndarray) -> float:
        """How far (m, in the plane) point ``p`` lies outside ``so``'s inner footprint (0 inside); for
        particles, outside their footprint now."""
        if so.body < 0:
            lo, hi = self.matter_box(so)
            dx = max(0.0, lo[0] - p[0], p[0] - hi[0])
            dy = max(0.0, lo[1] - p[1], p[1] - hi[1])
            return float(math.hypot(dx, dy))
        (lx, ly, _), (ix, iy, _) = self._footprint(so, p)
        return float(math.hypot(max(0.0, abs(lx) - ix), max(0.0, abs(ly) - iy)))

    def geom_mask(self, geoms: Iterable[int]) -> np.ndarray:
        """A boolean mask over the model's geoms, true at ``geoms`` (for :meth:`touching`)."""
        mask = np.zeros(self.m.ngeom, dtype=bool)
        mask[list(geoms)] = True
        return mask

    def touching(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Is there a contact now between a geom of mask ``a`` and a geom of mask ``b``
        (:meth:`geom_mask`)? One look at MuJoCo's contact arrays, not a Python loop over contacts."""
        if self.d.ncon == 0:
            return False
        c = self.d.contact
        g1, g2 = c.geom1, c.geom2
        return bool(np.any((a[g1] & b[g2]) | (a[g2] & b[g1])))

    def goto_above(self, p: np.ndarray, quat: Iterable[float] | None = None) -> None:
        self.move_to((p[0], p[1], TRAVEL_Z), quat)

    def put_back(self, so: SceneObject) -> None:
        """Carry what is held to ``so``'s home slot, set it down, release and rise."""
        home = so.home
        if so.made:  # a made object has no home on the table: its spot
            x, y = self.scene.staging[so.label]
            home = (x, y, so.spec.size[2])
        self.goto_above(np.array(home), quat=(1, 0, 0, 0))
        self.move_to((home[0], home[1], home[2] + so.spec.size[2] + 0.006))
        self.release()
        self.dwell(0.05)
        self.move_to((home[0], home[1], TRAVEL_Z))

    def aim(self, p: Iterable[float]) -> np.ndarray:
        """``p`` offset (in x, y) by the attempt's aim error."""
        q = np.array(list(p), dtype=float)
        q[0] += self.noise.aim[0]
        q[1] += self.noise.aim[1]
        return q

    def pick(self, so: SceneObject) -> bool:
        """Approach ``so``'s grasp site from above (off by the attempt's grasp error), grasp, lift to
        travel height. True if grasped. Over it, the site is looked at again: a body that was still
        creeping (dough made among the particles of its container rose 2 cm, below the settling speed,
        while the gripper travelled to it, and was missed by 2.2 cm: official 0083 pastel FU 50) is
        grasped where it is now."""
        p = self._grasp_point(so)
        self.goto_above(p, quat=(1, 0, 0, 0))
        q = self._grasp_point(so)
        if float(np.linalg.norm(q - p)) > REAIM:
            p = q
            self.goto_above(p, quat=(1, 0, 0, 0))
        self.move_to(p)
        ok = self.grasp(so.site, so.eq)
        self.move_to((p[0], p[1], TRAVEL_Z))
        return ok

    def _grasp_point(self, so: SceneObject) -> np.ndarray:
        """Where the gripper closes on ``so`` now: its grasp site, off by the attempt's grasp error."""
        p = self.site_pos(so)
        p[0] += self.noise.grasp[0]
        p[1] += self.noise.grasp[1]
        return p


def _unit(q: np.ndarray) -> np.ndarray:
    return q / np.linalg.norm(q)


def _every(observer: Callable[[Driver], None]) -> int:
    return max(1, int(getattr(observer, "every", 1)))


def min_jerk(
    p0: np.ndarray, p1: np.ndarray, q0: np.ndarray, q1: np.ndarray, n: int
) -> tuple[np.ndarray, np.ndarray]:
    """The ``n`` set-points (positions ``(n, 3)``, unit quaternions ``(n, 4)``) of a minimum-jerk
    segment from ``(p0, q0)`` to ``(p1, q1)``, at steps ``1 .. n``: the same floating-point values as
    evaluating ``s(x) = x³(10 − 15x + 6x²)`` at ``x = i / n`` step by step (same operations, same order;
    a 4-vector's norm sums its squares in order along either axis)."""
    x = np.arange(1, n + 1) / n
    s = (x * x * x * (10 - 15 * x + 6 * x * x))[:, None]
    q = q0 + s * (q1 - q0)
    return p0 + s * (p1 - p0), q / np.linalg.norm(q, axis=1)[:, None]


def quat_about(axis: tuple[float, float, float], angle: float) -> np.ndarray:
    ax = np.asarray(axis, dtype=float)
    return np.array([math.cos(angle / 2), *(math.sin(angle / 2) * ax)])


def qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, a, b)
    return out

"""The driver's bulk stepping (set-points computed at once, ``mj_step(nstep=k)`` between observer calls)
takes the very steps of the plain per-step loop: same state bit for bit, observers at the same steps."""

from __future__ import annotations

import math

import mujoco
import numpy as np
from units import obj, unit

from executor.motion.driver import MIN_T, SPEED, Driver, min_jerk
from executor.scene import build_scene


def _scene():
    u = unit([obj("banana", "cut"), obj("bowl", "empty")], "add", [obj("bowl", ingredients=("banana",))])
    return build_scene([u], [], labels=["banana", "bowl", "plate"])


def _unit(q: np.ndarray) -> np.ndarray:
    return q / np.linalg.norm(q)


def _reference_move(drv: Driver, p1: np.ndarray, q1: np.ndarray, seen: list[int], every: int) -> None:
    """A minimum-jerk segment the plain way: the set-point evaluated, one step, the observer asked, per
    step."""
    m, d, mid = drv.m, drv.d, drv.scene.gripper_mocap
    p0, q0 = drv.pos, drv.quat
    if float(np.dot(q0, q1)) < 0:
        q1 = -q1
    ang = 2 * math.acos(min(1.0, abs(float(np.dot(q0, q1)))))
    n = max(1, round(max(MIN_T, float(np.linalg.norm(p1 - p0)) / SPEED, ang / 2.5) / m.opt.timestep))
    for i in range(1, n + 1):
        x = i / n
        s = x * x * x * (10 - 15 * x + 6 * x * x)
        d.mocap_pos[mid] = p0 + s * (p1 - p0)
        d.mocap_quat[mid] = _unit(q0 + s * (q1 - q0))
        mujoco.mj_step(m, d)
        drv.step += 1
        if drv.step % every == 0:
            seen.append(drv.step)


def _reference_dwell(drv: Driver, n: int, seen: list[int], every: int) -> None:
    for _ in range(n):
        mujoco.mj_step(drv.m, drv.d)
        drv.step += 1
        if drv.step % every == 0:
            seen.append(drv.step)


def test_min_jerk_matches_the_per_step_formula_bit_for_bit() -> None:
    rng = np.random.default_rng(3)
    for n in (1, 2, 7, 40, 333):
        p0, p1 = rng.normal(size=3), rng.normal(size=3)
        q0, q1 = _unit(rng.normal(size=4)), _unit(rng.normal(size=4))
        ps, qs = min_jerk(p0, p1, q0, q1, n)
        assert ps.shape == (n, 3) and qs.shape == (n, 4)
        for i in range(1, n + 1):
            x = i / n
            s = x * x * x * (10 - 15 * x + 6 * x * x)
            assert np.array_equal(ps[i - 1], p0 + s * (p1 - p0))
            assert np.array_equal(qs[i - 1], _unit(q0 + s * (q1 - q0)))
        assert np.allclose(ps[-1], p1) and np.allclose(qs[-1], q1)


class _Every:
    def __init__(self, every: int) -> None:
        self.every = every
        self.seen: list[int] = []

    def __call__(self, drv: Driver) -> None:
        self.seen.append(drv.step)


def test_bulk_stepping_takes_the_steps_of_the_plain_loop() -> None:
    every = 7
    bulk, plain = _scene(), _scene()
    sparse, dense = _Every(every), []
    a = Driver(bulk, [sparse, lambda drv: dense.append(drv.step)])  # one observer at a rate, one every step
    b = Driver(plain)
    seen: list[int] = []
    q = np.array([math.cos(0.4), 0.0, math.sin(0.4), 0.0])
    target = bulk.data.site_xpos[bulk.objects["banana"].site].copy()
    above = target + np.array([0, 0, 0.2])
    a.move_to(above, q)
    _reference_move(b, above, q, seen, every)
    a.dwell(0.1)  # 33 steps, held control
    _reference_dwell(b, 33, seen, every)
    a.move_to(target)
    _reference_move(b, target, b.quat, seen, every)
    a.advance(5, monitor=lambda: None)
    _reference_dwell(b, 5, seen, every)
    assert a.step == b.step > 200
    assert sparse.seen == seen and len(seen) == a.step // every
    assert dense == list(range(1, a.step + 1))
    for field in ("qpos", "qvel", "mocap_pos", "mocap_quat", "xpos"):
        assert np.array_equal(getattr(bulk.data, field), getattr(plain.data, field)), field


def test_the_pose_sampler_samples_at_its_rate_what_mujoco_holds() -> None:
    from executor.sampling import PoseSampler

    scene = _scene()
    sampler = PoseSampler(scene, 7)
    ids = scene.pose_bodies
    want: list[tuple[int, np.ndarray, np.ndarray]] = []

    def every_step(drv: Driver) -> None:
        if drv.step % 7 == 0:
            want.append((drv.step, drv.d.xpos[ids].copy(), drv.d.xquat[ids][:, [1, 2, 3, 0]].copy()))

    drv = Driver(scene, [sampler, every_step])
    drv.move_to(drv.pos + np.array([0.1, 0.05, -0.2]))
    drv.dwell(0.05)
    batch = sampler.flush()
    assert batch is not None and sampler.flush() is None
    assert batch.steps.tolist() == [s for s, _, _ in want] and len(want) > 5
    assert batch.sim_ns.tolist() == [s * drv.dt_ns for s, _, _ in want]
    assert np.array_equal(batch.positions, np.stack([p for _, p, _ in want]))
    assert np.array_equal(batch.quats_xyzw, np.stack([q for _, _, q in want]))
    assert batch.positions.shape == (len(want), len(ids), 3) and batch.quats_xyzw.flags.c_contiguous


def test_touching_agrees_with_a_loop_over_the_contacts() -> None:
    scene = _scene()
    drv = Driver(scene)
    drv.advance(4)  # bodies placed on the table: their resting contacts before they fall asleep
    d = drv.d
    pairs = {(int(d.contact[i].geom1), int(d.contact[i].geom2)) for i in range(d.ncon)}
    assert pairs
    rng = np.random.default_rng(1)
    ngeom = drv.m.ngeom
    g1, g2 = next(iter(pairs))
    cases = [({g1}, {g2}), ({g2}, {g1}), ({g1}, {g1}), (set(), {g2})]
    cases += [(set(rng.choice(ngeom, 3).tolist()), set(rng.choice(ngeom, 5).tolist())) for _ in range(40)]
    for a, b in cases:
        want = any((x in a and y in b) or (y in a and x in b) for x, y in pairs)
        assert drv.touching(drv.geom_mask(a), drv.geom_mask(b)) is want, (a, b)
    assert drv.touching(drv.geom_mask({g1}), drv.geom_mask({g2}))

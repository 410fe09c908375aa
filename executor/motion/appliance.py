"""Appliances: ``switch`` (the finger pushes the knob's lever round its hinge) and ``heat`` (the subject
stands on a switched-on appliance while its temperature integrates).

Heating model (documented, simple, and run in compressed time): the appliance is a heat source at
:data:`SOURCE_C` when its knob is on (angle ≥ :data:`SWITCH_ON_MIN`). During :data:`HEAT_S` simulated
seconds the subject's temperature follows
``dT/dt = (f·p·(SOURCE_C − T) − (1 − f)·LOSS·(T − ROOM_C)) / TAU`` where ``f`` is the share of the
subject's footprint that rests on the appliance's heated zone (the middle :data:`ZONE_SHARE` of its top:
a burner, an oven's rack; 0 when it is not on it, or when the knob is off) and ``p`` the appliance's
delivered power relative to nominal: the knob's angle over :data:`~executor.scene.bodies.KNOB_ON` times
``1 + power error`` of the attempt's perturbation (:mod:`executor.motion.perturb`), never negative.
It succeeds when ``T`` reaches the motion's threshold (:data:`NEED_C`: melt 50 °C … broil 170 °C).
One simulated second stands for about a minute of cooking. The model has no phase change (boiling water
is not held at 100 °C): it decides whether the contents got hot enough, not how hot they are.
"""

from __future__ import annotations

import math

import numpy as np

from executor.motion.checks import (
    DEFAULT_NEED,
    HEAT_NEED,
    SWITCH_OFF_MAX,
    SWITCH_ON_MIN,
    PrimitiveCheck,
    fail,
)
from executor.motion.driver import TRAVEL_Z, Driver
from executor.motion.tooling import Finger
from executor.motion.transfer import carry_one, contents
from executor.scene.bodies import KNOB_LEVER, KNOB_ON
from executor.scene.kinds import APPLIANCE
from executor.scene.model import SceneObject

SWEEP_START = 0.8  # rad behind the lever where the finger comes down
#: a vessel standing with this share of its footprint on the heated zone is heated where it stands: a
#: cook does not lift a covered pot off the burner to set it down again (course cilantro-lime rice
#: h2 FU 32: the gripper came down on the lid over the pot's grasp point, the lid fell and the pot
#: came down on its own spilled contents)
ON_ZONE = 0.9
FINGER_LIFT = 0.025  # m: the finger's centre above the knob (its lower end overlaps the lever)

ROOM_C = 20.0
SOURCE_C = 200.0
TAU = 1.0  # s
LOSS = 0.2
HEAT_S = 3.0
ZONE_SHARE = 0.6  # the heated zone: this share of the appliance top's half widths, about its centre
NEED_C = {m: t.value for m, t in HEAT_NEED.items()}  # the table of executor.motion.checks
DEFAULT_NEED_C = DEFAULT_NEED.value


def knob_angle(drv: Driver, app: SceneObject) -> float:
    return float(drv.d.qpos[app.knob_qpos]) if app.knob_qpos is not None else 0.0


def is_on(drv: Driver, app: SceneObject) -> bool:
    return knob_angle(drv, app) >= SWITCH_ON_MIN


def switch(drv: Driver, app: SceneObject, on: bool, aim: SceneObject) -> PrimitiveCheck:
    """Push ``app``'s knob lever round to on (or off) with the finger, circling the knob of ``aim``."""
    if app.knob_body is None or aim.knob_body is None:
        return fail(f"{app.label} has no knob", "knob angle (rad)")
    k = drv.aim(drv.d.xpos[aim.knob_body])
    theta = float(drv.d.qpos[aim.knob_qpos]) if aim.knob_qpos is not None else 0.0
    goal = KNOB_ON if on else 0.0
    rho = 0.75 * KNOB_LEVER
    if on:
        a0, a1 = theta - SWEEP_START, goal + 0.15
    else:
        a0, a1 = theta + SWEEP_START, goal - 0.05
    z = k[2] + FINGER_LIFT

    def at(a: float) -> tuple[float, float, float]:
        return (k[0] + rho * math.cos(a), k[1] + rho * math.sin(a), z)

    drv.goto_above(np.array(at(a0)), quat=(1, 0, 0, 0))
    # the finger is the tool only while it pushes the lever: it comes down and rises as the gripper
    # travels, colliding with nothing. Rising (and, at a knob already on, coming down beside the lever)
    # it struck the bowl that overhangs a mixer's front over the knob and tipped it off (official 0058
    # chocolate cake FU 23 and 55; the water poured into the bowl next all spilled)
    drv.move_to(at(a0), speed=0.3)
    with Finger(drv):
        n = max(2, int(abs(a1 - a0) / 0.15))
        for i in range(1, n + 1):
            drv.move_to(at(a0 + (a1 - a0) * i / n), speed=0.15)
    drv.move_to((drv.pos[0], drv.pos[1], TRAVEL_Z))
    drv.dwell(0.05)
    a = knob_angle(drv, app)
    if on:
        ok = a >= SWITCH_ON_MIN
        why = f"knob of {app.label} turned to {a:.2f} rad (on needs ≥ {SWITCH_ON_MIN})"
        if not ok and abs(a - theta) < 0.05:
            why = f"finger missed the knob lever of {app.label} (knob stayed at {a:.2f} rad)"
        return PrimitiveCheck(ok, why, a, SWITCH_ON_MIN, "knob angle (rad)")
    ok = a <= SWITCH_OFF_MAX
    why = f"knob of {app.label} turned to {a:.2f} rad (off needs ≤ {SWITCH_OFF_MAX})"
    if not ok and abs(a - theta) < 0.05:
        why = f"finger missed the knob lever of {app.label} (knob stayed at {a:.2f} rad)"
    return PrimitiveCheck(ok, why, a, SWITCH_OFF_MAX, "knob angle (rad)")


def on_top_share(drv: Driver, subj: SceneObject, app: SceneObject) -> float:
    """Share of ``subj``'s footprint resting on ``app``'s heated zone (0 when it is not down on it); a
    subject wider than the zone counts as fully on it when centred."""
    d = drv.d
    p, q = d.xpos[subj.body], d.xpos[app.body]
    sx, sy, sz = subj.spec.size
    ax, ay, az = app.spec.size
    ax, ay = ZONE_SHARE * ax, ZONE_SHARE * ay
    bottom, top = p[2] - sz, q[2] + az
    if not -0.01 <= bottom - top <= 0.02:
        return 0.0
    ox = max(0.0, min(p[0] + sx, q[0] + ax) - max(p[0] - sx, q[0] - ax))
    oy = max(0.0, min(p[1] + sy, q[1] + ay) - max(p[1] - sy, q[1] - ay))
    return float(ox * oy / (4 * min(sx, ax) * min(sy, ay)))


def clear_zone(drv: Driver, subj: SceneObject, app: SceneObject) -> None:
    """Take what stands on ``app``'s heated zone, other than ``subj`` and what it holds, off to its table
    spot: the pot a cook is done with makes room on the burner for the next (a second pot set down
    beside it stood off the zone and stayed at room temperature)."""
    sc = drv.scene
    held = {subj.label, *(so.label for so in contents(drv, subj))}
    for so in list(sc.objects.values()):
        if (
            so.label in held
            or so.label not in sc.present
            or so.body < 0
            or not so.free
            or so.kind == APPLIANCE
        ):
            continue
        if on_top_share(drv, so, app) > 0.0:
            carry_one(drv, so, None, None)


def heat(drv: Driver, subj: SceneObject, app: SceneObject, motion: str, aim: SceneObject) -> PrimitiveCheck:
    """Set ``subj`` down on ``app`` (aimed at ``aim``), then integrate its temperature (module docstring)."""
    need = NEED_C.get(motion, DEFAULT_NEED_C)
    if subj.free and on_top_share(drv, subj, app) < ON_ZONE:
        clear_zone(drv, subj, app)
        placed = carry_one(drv, subj, app, aim)
        if placed.measure == "grasp":
            return placed
    t = drv.temps.get(subj.label, ROOM_C)
    dt = drv.m.opt.timestep
    power = max(0.0, knob_angle(drv, app) / KNOB_ON * (1.0 + drv.noise.power))
    shares: list[float] = []
    state = [t]

    def integrate() -> None:
        f = on_top_share(drv, subj, app) if is_on(drv, app) else 0.0
        shares.append(f)
        tt = state[0]
        state[0] = tt + dt * (f * power * (SOURCE_C - tt) - (1 - f) * LOSS * (tt - ROOM_C)) / TAU

    drv.dwell(HEAT_S, monitor=integrate)
    t = state[0]
    drv.temps[subj.label] = t
    share = float(np.mean(shares)) if shares else 0.0
    ok = t >= need
    if not is_on(drv, app):
        why = f"{app.label} is off: {subj.label} stayed at {t:.0f} °C (need {need:.0f} °C)"
    elif ok:
        why = f"{subj.label} reached {t:.0f} °C on {app.label} (need {need:.0f} °C)"
    else:
        why = (
            f"{subj.label} reached only {t:.0f} °C (need {need:.0f} °C): "
            f"{share:.0%} of it stood on the heated zone of {app.label} at {power:.0%} power"
        )
    return PrimitiveCheck(ok, why, t, need, "temperature (°C)")

"""Motion primitives: the motion → family table, the roles of a unit, the trajectories and their checks.

Families
--------
Every motion of ``shared/foon-data/course/motion.txt`` and ``foon/examples/motions.txt`` is in
:data:`FAMILY` (one table). A motion absent from it is matched by the first word of its name
(``"chop finely"`` → ``chop``), else it is ``generic``.

Each family: the trajectory (mocap gripper, minimum-jerk segments) → the physical check (computed from
the simulation state):

* **carry** — approach the subject, grasp (weld), lift, travel, drop it just above the target's rim,
  release, settle → the subject's centre rests (speed < 5 cm/s) inside the target's inner footprint, no
  higher than its rim plus its own height; with no target, on the table at its staging spot.
* **pour** — per poured material: grasp the vessel holding most of its particles, travel over the
  target, tilt past the horizontal up high, lower the mouth while tilting on to 2.2 rad, hold, untilt,
  put the vessel back → at least :data:`POUR_SHARE` of the particles that were in the vessel land inside
  the target; a vessel without particles: its mouth was over the target while tilted past 90°.
* **cut** — grasp the tool (knife…; else the gripper is the tool), :data:`CUT_STROKES` vertical strokes
  over the subject, put the tool back → every stroke brings the tool within 2 mm of the subject (signed
  geom distance, ``mj_geomDistance``); on success the subject turns darker and flatter (the visual
  state change: geom colour and height).
* **mix** — grasp the tool (spoon, whisk…; else the gripper), hold it upright, :data:`MIX_TURNS`
  circles inside the container skimming its contents, put the tool back → the tool tip stayed inside
  the container's footprint, no more than 2 cm over its rim, for ≥ 90 % of the circling, and swept
  ≥ 1.5 turns round where the container stood.
* **switch** — grasp the appliance's knob (weld), turn the gripper about the knob axis to the on (or
  off) angle, release → the knob's hinge angle passed the threshold (≥ 1.2 rad on, ≤ 0.3 rad off).
* **generic** — approach the subject's top and dwell → the gripper came within 4 cm of the subject's
  grasp point during the dwell.

Roles (:func:`resolve_roles`): the *target* is the input whose label reappears among the outputs with
more ingredients, else the container named by an output's ``in [X]``, else the first container (or
appliance) input; the *tool* is the first utensil input; the *subject* is the first input that is
neither. A family whose roles cannot be filled (a switch with no appliance, a mix with no container…)
runs as ``generic`` and says so in :attr:`Roles.note`. A ``carry`` whose subject is a liquid or powder is
executed as a ``pour`` of it (you cannot pick up milk). ``Roles.family`` — the family actually executed —
is what ``FUStarted.family`` reports.

Every primitive takes ``aim``: the label the motion is directed at instead of the role it should act on
(a deliberately wrong target for tests); the check still judges the real role.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # headless: must precede the first mujoco import

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass

import mujoco
import numpy as np

from executor.kinds import APPLIANCE, CONTAINER, PARTICLE, UTENSIL
from executor.scene import KNOB_ON, Scene, SceneObject
from foon.model import FunctionalUnit, motion_base

CARRY, POUR, CUT, MIX, SWITCH, GENERIC = "carry", "pour", "cut", "mix", "switch", "generic"
FAMILIES = (CARRY, POUR, CUT, MIX, SWITCH, GENERIC)


def _fam(family: str, names: str) -> dict[str, str]:
    return {n.strip(): family for n in names.split("|") if n.strip()}


#: motion base name → family (course motion table and the bundled example, plus common synonyms).
FAMILY: dict[str, str] = {
    **_fam(
        CARRY,
        "pick-and-place|place|add|insert|put inside|remove|take out|throw away|cover|uncover|attach|detach|"
        "wrap|unwrap|tuck ends|tear and place|tear and cover|scoop and place|flip and place|flip and stack|"
        "place and spread|dip|chill|freeze|defrost|flip|move|put|transfer|pick up",
    ),
    **_fam(
        POUR,
        "pour|pour and blend|pour and mix|pour and stir|pour and spread|pour and scrape|pour and strain|"
        "scoop and pour|mix and pour|scrape and pour|grind and pour|sprinkle|grind and sprinkle|drain|fill|"
        "drip|spray|sift|coat|squeeze|squeeze and scrape",
    ),
    **_fam(
        CUT,
        "chop|cut|slice|dice|mince|cut open|cut with slits|cut off ends|cut off skin|cut in half|make slits|"
        "peel|core|grate|shave|tear|tear apart|rip open|break|break apart|crack|divide|take apart|pull apart|"
        "poke|julienne|cube",
    ),
    **_fam(
        MIX,
        "mix|stir|whisk|blend|beat|fold|combine|cook and stir|stir and strain|stir and melt|stir and fry|"
        "mix and mash|mash|knead|shake|cook and shake|grind|scrape|skim|rub|spread|scoop and spread|"
        "cook and spread|brush",
    ),
    **_fam(SWITCH, "turn on|turn off|preheat|light|switch on|switch off"),
    **_fam(
        GENERIC,
        "scoop|measure|rinse|wash|open|close|fry|cook|simmer|bake|boil|heat|broil|toast|melt|brew|roll|"
        "shape|roll and shape|fold and pinch|press|press and cook|fry and flip|cook and flip|sit|ferment|"
        "soak|cool down|rim|hold|wait",
    ),
}

# tuning (metres, seconds, radians)
SPEED = 0.6  # m/s average speed of a travel segment
ANG_SPEED = 2.5  # rad/s
MIN_T = 0.12  # s, shortest segment
TRAVEL_Z = 0.42  # gripper height while travelling
GRASP_TOL = 0.02  # m: the gripper must be this close to a grasp site for the weld to engage
POUR_SHARE = 0.5
POUR_TILT = 2.2
POUR_LEAD = 0.3  # pivot offset per metre of vessel height (measured: compensates the stream's drift)
POUR_ANG_SPEED = 1.0  # rad/s: a slow tilt so the particles flow out instead of being flung
CUT_STROKES = 3
CUT_DEPTH = 0.008
CUT_HIT = 0.002
MIX_TURNS = 2
MIX_INSIDE = 0.9
MIX_RIM_SLACK = 0.02  # the tip may ride up to 2 cm over the rim on a full vessel
MIX_SWEEP = 1.5 * 2 * math.pi
SWITCH_ON_MIN = 1.2
SWITCH_OFF_MAX = 0.3
SETTLE_SPEED = 0.05
APPROACH_TOL = 0.04


def family_of(motion: str) -> str:
    """The primitive family of a motion name (``*`` and case ignored)."""
    base = motion_base(motion)
    if base in FAMILY:
        return FAMILY[base]
    head = base.split(" ")[0] if base else ""
    return FAMILY.get(head, GENERIC)


@dataclass(frozen=True)
class Check:
    """Outcome of a primitive's physical check: ``value`` compared with ``threshold`` as ``why`` says."""

    ok: bool
    why: str
    value: float = 0.0
    threshold: float = 0.0


@dataclass(frozen=True)
class Roles:
    family: str  # the family actually executed
    subject: str | None = None
    target: str | None = None
    tool: str | None = None
    materials: tuple[str, ...] = ()
    note: str = ""
    switch_on: bool = True  # switch: turn on (False: off)


# -------------------------------------------------------------------------------------------------
# roles
# -------------------------------------------------------------------------------------------------
def resolve_roles(unit: FunctionalUnit, scene: Scene, family: str | None = None) -> Roles:
    """Who does what in ``unit`` (see the module docstring). Labels without a body are ignored."""
    fam = family or family_of(unit.motion.name)
    objs = scene.objects
    labels = [o.label for o in unit.inputs if o.label in objs]
    labels = list(dict.fromkeys(labels))
    kinds = {lab: objs[lab].kind for lab in labels}
    target = _target(unit, scene)
    tool = next((lab for lab in labels if kinds[lab] == UTENSIL and lab != target), None)
    subject = next(
        (
            lab
            for lab in labels
            if lab not in (target, tool) and kinds[lab] not in (CONTAINER, APPLIANCE, UTENSIL)
        ),
        None,
    )
    if subject is None:
        subject = next((lab for lab in labels if lab not in (target, tool)), None)
    materials = tuple(lab for lab in labels if kinds[lab] == PARTICLE and objs[lab].particles)

    def generic(why: str) -> Roles:
        subj = subject or target or tool or (labels[0] if labels else None)
        return Roles(GENERIC, subj, None, None, (), why)

    if fam == CARRY:
        if subject is not None and kinds.get(subject) == PARTICLE and target is not None:
            held_in = {o.container for o in unit.inputs if o.label == subject}
            if target in held_in:  # e.g. "remove" the cover of a bottle of oil: nothing moves in
                return generic(f"carry: {subject!r} is already in {target!r}")
            return Roles(POUR, subject, target, None, (subject,), f"carry of {subject!r} executed as a pour")
        if subject is None or not objs[subject].free:
            return generic("carry: nothing graspable to move")
        return Roles(CARRY, subject, target if target != subject else None)
    if fam == POUR:
        if target is None:
            return generic("pour: no target vessel")
        if materials:
            return Roles(POUR, materials[0], target, None, materials)
        src = next((lab for lab in labels if kinds[lab] == CONTAINER and lab != target), None)
        if src is None:
            return generic("pour: nothing to pour from")
        return Roles(POUR, src, target)
    if fam == CUT:
        if subject is None:
            return generic("cut: nothing to cut")
        return Roles(CUT, subject, None, tool)
    if fam == MIX:
        vessel = target if target is not None and kinds.get(target) == CONTAINER else None
        if vessel is None:
            vessel = next((lab for lab in labels if kinds[lab] == CONTAINER), None)
        if vessel is None:
            return generic("mix: no container")
        return Roles(MIX, vessel, vessel, tool)
    if fam == SWITCH:
        app = next((lab for lab in labels if kinds[lab] == APPLIANCE), None)
        if app is None:
            return generic("switch: no appliance with a knob")
        on = "off" not in motion_base(unit.motion.name).split()
        return Roles(SWITCH, app, app, switch_on=on)
    return generic("")


def _target(unit: FunctionalUnit, scene: Scene) -> str | None:
    """The body things go into or onto (never a liquid/powder or a tool)."""
    objs = scene.objects

    def ok(label: str | None) -> bool:
        return label is not None and label in objs and objs[label].kind not in (PARTICLE, UTENSIL)

    out_by_label: dict[str, int] = {}
    for o in unit.outputs:
        out_by_label[o.label] = max(out_by_label.get(o.label, 0), len(o.ingredients))
    for o in unit.inputs:
        if ok(o.label) and o.label in out_by_label and out_by_label[o.label] > len(o.ingredients):
            return o.label
    for o in unit.outputs:
        if ok(o.container) and o.container != o.label:
            return o.container
    for o in unit.inputs:
        if ok(o.label) and objs[o.label].kind in (CONTAINER, APPLIANCE):
            return o.label
    return None


# -------------------------------------------------------------------------------------------------
# the driver: mocap trajectories, grasping, stepping
# -------------------------------------------------------------------------------------------------
Monitor = Callable[[], None]


class Driver:
    """Steps the simulation while moving the mocap gripper. ``observers`` run after every step."""

    def __init__(self, scene: Scene, observers: Iterable[Callable[[Driver], None]] = ()) -> None:
        self.scene = scene
        self.m = scene.model
        self.d = scene.data
        self.step = 0
        self.dt_ns = round(self.m.opt.timestep * 1e9)
        self.observers = list(observers)
        # eq, site, and the site's saved pos, quat and sameframe flag
        self._held: tuple[int, int, np.ndarray, np.ndarray, int] | None = None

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
        m, d = self.m, self.d
        for _ in range(n):
            mujoco.mj_step(m, d)
            self.step += 1
            if monitor is not None:
                monitor()
            for ob in self.observers:
                ob(self)

    def dwell(self, seconds: float, monitor: Monitor | None = None) -> None:
        self.advance(max(1, round(seconds / self.m.opt.timestep)), monitor)

    def move_to(
        self,
        pos: Iterable[float],
        quat: Iterable[float] | None = None,
        *,
        speed: float = SPEED,
        ang_speed: float = ANG_SPEED,
        monitor: Monitor | None = None,
    ) -> None:
        """Minimum-jerk segment from the current mocap pose to ``pos`` (and ``quat``, wxyz)."""
        p0, q0 = self.pos, self.quat
        p1 = np.asarray(list(pos), dtype=float)
        q1 = q0 if quat is None else _unit(np.asarray(list(quat), dtype=float))
        if float(np.dot(q0, q1)) < 0:
            q1 = -q1
        ang = 2 * math.acos(min(1.0, abs(float(np.dot(q0, q1)))))
        t = max(MIN_T, float(np.linalg.norm(p1 - p0)) / speed, ang / ang_speed)
        n = max(1, round(t / self.m.opt.timestep))
        mid = self.scene.gripper_mocap
        m, d = self.m, self.d
        for i in range(1, n + 1):
            x = i / n
            s = x * x * x * (10 - 15 * x + 6 * x * x)
            d.mocap_pos[mid] = p0 + s * (p1 - p0)
            d.mocap_quat[mid] = _unit(q0 + s * (q1 - q0))
            mujoco.mj_step(m, d)
            self.step += 1
            if monitor is not None:
                monitor()
            for ob in self.observers:
                ob(self)

    def grasp(self, site: int, eq: int | None) -> bool:
        """Engage the weld ``eq`` if the gripper is within :data:`GRASP_TOL` of ``site``; True if engaged."""
        m, d = self.m, self.d
        if eq is None or self._held is not None:
            return False
        grip = d.site_xpos[self.scene.gripper_site]
        if float(np.linalg.norm(grip - d.site_xpos[site])) > GRASP_TOL:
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
        self._held = (eq, site, *saved)
        return True

    def release(self) -> None:
        if self._held is None:
            return
        eq, site, pos, quat, sameframe = self._held
        self.d.eq_active[eq] = 0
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
            return float(d.xpos[list(so.particles)][:, 2].max()) + float(m.geom_size[so.particle_geoms[0], 0])
        return max(
            float(d.geom_xpos[g][2] + abs(d.geom_xmat[g].reshape(3, 3)[2]) @ m.geom_size[g]) for g in so.geoms
        )

    def local(self, so: SceneObject, p: np.ndarray) -> np.ndarray:
        r = self.d.xmat[so.body].reshape(3, 3)
        return r.T @ (np.asarray(p) - self.d.xpos[so.body])

    def inside(self, so: SceneObject, p: np.ndarray, above: float = 0.0) -> bool:
        """Is point ``p`` within ``so``'s inner footprint, between its bottom and its top plus ``above``?"""
        lx, ly, lz = self.local(so, p)
        ix, iy = so.inner
        hz = so.spec.size[2]
        return abs(lx) <= ix and abs(ly) <= iy and -hz <= lz <= hz + above

    def goto_above(self, p: np.ndarray, quat: Iterable[float] | None = None) -> None:
        self.move_to((p[0], p[1], TRAVEL_Z), quat)

    def put_back(self, so: SceneObject) -> None:
        """Carry what is held to ``so``'s home slot, set it down, release and rise."""
        home = so.home
        self.goto_above(np.array(home), quat=(1, 0, 0, 0))
        self.move_to((home[0], home[1], 2 * so.spec.size[2] + 0.006))
        self.release()
        self.dwell(0.05)
        self.move_to((home[0], home[1], TRAVEL_Z))

    def pick(self, so: SceneObject) -> bool:
        """Approach ``so``'s grasp site from above, grasp, lift to travel height. True if grasped."""
        p = self.site_pos(so)
        self.goto_above(p, quat=(1, 0, 0, 0))
        self.move_to(p)
        ok = self.grasp(so.site, so.eq)
        self.move_to((p[0], p[1], TRAVEL_Z))
        return ok


def _unit(q: np.ndarray) -> np.ndarray:
    return q / np.linalg.norm(q)


def _quat_about(axis: tuple[float, float, float], angle: float) -> np.ndarray:
    ax = np.asarray(axis, dtype=float)
    return np.array([math.cos(angle / 2), *(math.sin(angle / 2) * ax)])


def _qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, a, b)
    return out


# -------------------------------------------------------------------------------------------------
# primitives
# -------------------------------------------------------------------------------------------------
def run_primitive(drv: Driver, roles: Roles, *, aim: str | None = None) -> Check:
    """Execute the primitive of ``roles.family`` and return its physical check."""
    fn = _PRIMITIVES[roles.family]
    try:
        return fn(drv, roles, aim)
    finally:
        drv.release()


def _aimed(drv: Driver, roles: Roles, aim: str | None, default: str | None) -> SceneObject | None:
    lab = aim if aim is not None else default
    return drv.scene.obj(lab) if lab is not None else None


def carry(drv: Driver, roles: Roles, aim: str | None) -> Check:
    sc = drv.scene
    subj = sc.objects[roles.subject] if roles.subject else None
    if subj is None:
        return Check(False, "carry: no subject")
    target = sc.obj(roles.target) if roles.target else None
    dest_obj = _aimed(drv, roles, aim, roles.target)
    if not drv.pick(subj):
        return Check(False, f"could not grasp {subj.label!r} (gripper not at its grasp point)")
    hz = subj.spec.size[2]
    if dest_obj is not None:
        drop = _drop_point(drv, dest_obj, subj)
    else:
        sx, sy = sc.staging[subj.label]
        drop = (sx, sy, 2 * hz + 0.006)
    drv.goto_above(np.array(drop))
    drv.move_to(drop)
    drv.release()
    drv.dwell(0.05)
    drv.move_to((drop[0], drop[1], TRAVEL_Z))
    drv.dwell(0.25)
    p = drv.d.xpos[subj.body].copy()
    v = float(np.linalg.norm(drv.d.cvel[subj.body][3:]))
    if target is None:
        sx, sy = sc.staging[subj.label]
        dist = math.hypot(p[0] - sx, p[1] - sy)
        ok = dist <= 0.08 and p[2] <= 2 * hz + 0.02 and v < SETTLE_SPEED
        return Check(
            ok, f"{subj.label} {dist:.3f} m from its table spot (≤ 0.08), speed {v:.3f} m/s", dist, 0.08
        )
    ins = drv.inside(target, p, above=hz + 0.01)
    ok = ins and v < SETTLE_SPEED
    where = "inside" if ins else "outside"
    return Check(ok, f"{subj.label} rests {where} {target.label} (speed {v:.3f} m/s)", float(ins), 1.0)


def _drop_point(drv: Driver, vessel: SceneObject, subj: SceneObject) -> tuple[float, float, float]:
    """Where to release ``subj`` over ``vessel``: of the centre and four points halfway to the walls,
    the one farthest from what already lies in it (first on ties), above its rim and its contents."""
    r = drv.d.xmat[vessel.body].reshape(3, 3)
    centre = drv.d.xpos[vessel.body]
    ix, iy = vessel.inner
    hx, hy, hz = subj.spec.size
    ax, ay = max(0.0, ix - hx) / 2, max(0.0, iy - hy) / 2
    offsets = [(0.0, 0.0), (ax, 0.0), (-ax, 0.0), (0.0, ay), (0.0, -ay)]
    inside = [
        drv.d.xpos[so.body]
        for so in drv.scene.objects.values()
        if so.body >= 0
        and so.free
        and so.label not in (vessel.label, subj.label)
        and drv.inside(vessel, drv.d.xpos[so.body], above=0.05)
    ]
    best, best_d = offsets[0], -1.0
    for off in offsets:
        p = centre + r @ np.array([off[0], off[1], 0.0])
        dist = min((math.hypot(p[0] - q[0], p[1] - q[1]) for q in inside), default=math.inf)
        if dist > best_d + 1e-9:
            best, best_d = off, dist
    p = centre + r @ np.array([best[0], best[1], 0.0])
    top = max(drv.top_z(vessel), _contents_top(drv, vessel))
    return (float(p[0]), float(p[1]), top + 2 * hz + 0.012)


def pour(drv: Driver, roles: Roles, aim: str | None) -> Check:
    sc = drv.scene
    target = sc.objects[roles.target] if roles.target else None
    if target is None:
        return Check(False, "pour: no target")
    dest = _aimed(drv, roles, aim, roles.target)
    assert dest is not None
    # (source vessel, particle ids tracked) per material
    plan: list[tuple[SceneObject, list[int]]] = []
    already: list[str] = []  # materials whose particles are in the target already (e.g. a retry)
    lost: list[str] = []
    if roles.materials:
        for mat in roles.materials:
            pids = list(sc.objects[mat].particles)
            src = _holder(drv, pids, exclude=target.label)
            if src is not None:
                inside = [b for b in pids if drv.inside(src, drv.d.xpos[b])]
                plan.append((src, inside))
            elif sum(drv.inside(target, drv.d.xpos[b], above=0.01) for b in pids) >= POUR_SHARE * len(pids):
                already.append(mat)
            else:
                lost.append(mat)
    elif roles.subject is not None:
        src = sc.objects[roles.subject]
        plan.append((src, _particles_inside(drv, src)))
    if lost:
        return Check(False, f"pour: no vessel holds {', '.join(lost)} and it is not in {target.label}")
    if not plan:
        return Check(True, f"{', '.join(already)} already in {target.label}", 1.0, POUR_SHARE)
    tracked: list[int] = []
    over = True
    for src, pids in plan:
        tracked.extend(pids)
        over = _pour_one(drv, src, dest, target, lead=bool(pids)) and over
    if tracked:
        landed = sum(1 for b in tracked if drv.inside(target, drv.d.xpos[b], above=0.01))
        share = landed / len(tracked)
        return Check(
            share >= POUR_SHARE,
            f"{landed}/{len(tracked)} particles landed in {target.label} "
            f"(share {share:.2f}, need {POUR_SHARE})",
            share,
            POUR_SHARE,
        )
    return Check(
        over, f"empty vessel tilted {'over' if over else 'away from'} {target.label}", float(over), 1.0
    )


def _pour_one(drv: Driver, src: SceneObject, dest: SceneObject, target: SceneObject, lead: bool) -> bool:
    """Pour from ``src`` over ``dest``; True if the mouth was over ``target`` all the time it was
    tilted past 90°. ``lead``: offset the pivot to aim the particles' stream (else aim the mouth)."""
    if not drv.pick(src):
        return False
    c = drv.site_pos(dest)
    top = drv.top_z(dest)
    h = 2 * src.spec.size[2]
    lip = max(src.inner) + 0.03  # the lower lip of the tilted mouth stays clear of the target's rim
    high = top + h + lip
    # tilting about +x points the mouth to -y: the particles roll down the vessel and leave the
    # mouth moving towards -y, so the pivot is moved towards +y by a share of the vessel's height
    y = c[1] + (POUR_LEAD * h if lead else 0.0)
    drv.goto_above(np.array([c[0], y, high]))
    drv.move_to((c[0], y, high), speed=SPEED)
    # tilt past the horizontal up high (the vessel swings aside), then lower the mouth and tilt on
    level = _qmul(_quat_about((1, 0, 0), math.pi / 2), drv.quat)
    drv.move_to((c[0], y, high), level, ang_speed=POUR_ANG_SPEED)
    tilted = _qmul(_quat_about((1, 0, 0), POUR_TILT - math.pi / 2), drv.quat)
    drv.move_to((c[0], y, top + lip), tilted, ang_speed=POUR_ANG_SPEED)
    mouth_over: list[bool] = []
    mouth_local = np.array([0.0, 0.0, src.spec.size[2]])

    def watch() -> None:
        r = drv.d.xmat[src.body].reshape(3, 3)
        if r[2, 2] < 0:  # the vessel's z axis points down: it is pouring
            p = drv.d.xpos[src.body] + r @ mouth_local
            mouth_over.append(drv.inside(target, p, above=0.3))

    drv.dwell(0.6, monitor=watch)
    drv.move_to((c[0], y, high), level)
    drv.move_to((c[0], y, high), (1, 0, 0, 0))
    drv.put_back(src)
    return bool(mouth_over) and all(mouth_over)


def _holder(drv: Driver, pids: list[int], exclude: str) -> SceneObject | None:
    best, n_best = None, 0
    for so in drv.scene.objects.values():
        if so.kind != CONTAINER or so.label == exclude:
            continue
        n = sum(1 for b in pids if drv.inside(so, drv.d.xpos[b]))
        if n > n_best:
            best, n_best = so, n
    return best


def _particles_inside(drv: Driver, src: SceneObject) -> list[int]:
    out: list[int] = []
    for so in drv.scene.objects.values():
        out.extend(b for b in so.particles if drv.inside(src, drv.d.xpos[b]))
    return out


def cut(drv: Driver, roles: Roles, aim: str | None) -> Check:
    sc = drv.scene
    subj = sc.objects[roles.subject] if roles.subject else None
    if subj is None:
        return Check(False, "cut: nothing to cut")
    over = _aimed(drv, roles, aim, roles.subject)
    assert over is not None
    tool = sc.obj(roles.tool) if roles.tool else None
    if tool is not None and not drv.pick(tool):
        drv.move_to((drv.pos[0], drv.pos[1], TRAVEL_Z))
        return Check(False, f"could not grasp the {tool.label}")
    tool_geoms = tool.geoms if tool is not None else (sc.gripper_geom,)
    subj_geoms = subj.particle_geoms if subj.body < 0 else subj.geoms
    # offset from the gripper to the tool's lowest point
    if tool is not None:
        low = drv.d.xpos[tool.body][2] - tool.spec.size[2]
        drop = float(drv.d.site_xpos[sc.gripper_site][2] - low)
    else:
        drop = 0.0
    yaw = _blade_yaw(drv, tool, over) if tool is not None else 0.0
    drv.goto_above(drv.site_pos(over), _qmul(_quat_about((0, 0, 1), yaw), drv.quat))
    hits = 0
    best = [math.inf]

    def watch() -> None:
        m, d = drv.m, drv.d
        for g1 in tool_geoms:
            for g2 in subj_geoms:
                dist = mujoco.mj_geomDistance(m, d, g1, g2, 0.05, None)
                best[0] = min(best[0], dist)

    for _ in range(CUT_STROKES):
        c, top = drv.centre(over), drv.top_z(over)  # follow the object if a stroke pushed it
        drv.move_to((c[0], c[1], top + drop + 0.05))
        best[0] = math.inf
        drv.move_to((c[0], c[1], top + drop - CUT_DEPTH), speed=0.3, monitor=watch)
        if best[0] <= CUT_HIT:
            hits += 1
    drv.move_to((drv.pos[0], drv.pos[1], TRAVEL_Z))
    if tool is not None:
        drv.put_back(tool)
    ok = hits >= CUT_STROKES
    if ok:
        _cut_look(drv, subj)
    return Check(ok, f"{hits}/{CUT_STROKES} strokes reached {subj.label}", float(hits), float(CUT_STROKES))


def _blade_yaw(drv: Driver, tool: SceneObject, over: SceneObject) -> float:
    """The turn about the vertical (0, ±45° or 90°) that gives the held blade the most clearance from
    whatever stands as high as the object to cut (first on ties), so a neighbour does not stop it."""
    blade = drv.d.xmat[tool.body].reshape(3, 3)[:2, 0]
    blade = blade / (np.linalg.norm(blade) or 1.0)
    c = drv.centre(over)
    top = drv.top_z(over)
    half = tool.spec.size[0]
    blockers = [
        (drv.d.xpos[so.body][:2], max(so.spec.size[0], so.spec.size[1]))
        for so in drv.scene.objects.values()
        if so.body >= 0
        and so.label not in (over.label, tool.label)
        and drv.top_z(so) > top - 0.01
        and not drv.inside(so, c)  # not the vessel the object lies in
    ]
    best, best_clear = 0.0, -math.inf
    for yaw in (0.0, math.pi / 2, math.pi / 4, -math.pi / 4):
        cy, sy = math.cos(yaw), math.sin(yaw)
        d = np.array([cy * blade[0] - sy * blade[1], sy * blade[0] + cy * blade[1]])
        a, b = c[:2] - half * d, c[:2] + half * d
        clear = min((_seg_dist(p, a, b) - r for p, r in blockers), default=math.inf)
        if clear > best_clear + 1e-9:
            best, best_clear = yaw, clear
    return best


def _seg_dist(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = min(1.0, max(0.0, float(np.dot(p - a, ab) / (np.dot(ab, ab) or 1.0))))
    return float(np.linalg.norm(p - (a + t * ab)))


def _cut_look(drv: Driver, so: SceneObject) -> None:
    """The visible state change of a cut: darker colour, flatter pieces (geom size, not the mass)."""
    m = drv.m
    for g in so.particle_geoms if so.body < 0 else so.geoms:
        m.geom_rgba[g, :3] *= 0.8
        if so.body >= 0 and m.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX:
            m.geom_size[g, 2] *= 0.7


def mix(drv: Driver, roles: Roles, aim: str | None) -> Check:
    sc = drv.scene
    vessel = sc.objects[roles.target] if roles.target else None
    if vessel is None:
        return Check(False, "mix: no container")
    over = _aimed(drv, roles, aim, roles.target)
    assert over is not None
    tool = sc.obj(roles.tool) if roles.tool else None
    upright = _quat_about((0, 1, 0), math.pi / 2)
    if tool is not None:
        if not drv.pick(tool):
            return Check(False, f"could not grasp the {tool.label}")
        drv.move_to(drv.pos, upright)
        # the tool's lower end in its own frame, and the gripper's offset from it
        r = drv.d.xmat[tool.body].reshape(3, 3)
        hx = tool.spec.size[0]
        ends = [np.array([hx, 0, 0]), np.array([-hx, 0, 0])]
        tip_local = min(ends, key=lambda e: float((drv.d.xpos[tool.body] + r @ e)[2]))

        def tip() -> np.ndarray:
            rr = drv.d.xmat[tool.body].reshape(3, 3)
            return drv.d.xpos[tool.body] + rr @ tip_local

    else:

        def tip() -> np.ndarray:
            return drv.d.site_xpos[sc.gripper_site].copy()

    offset = drv.d.site_xpos[sc.gripper_site] - tip()
    c = drv.site_pos(over)
    floor = float(drv.d.xpos[over.body][2] - over.spec.size[2] + 2 * over.spec.wall)
    rim = float(drv.d.xpos[over.body][2] + over.spec.size[2])
    # the tip skims the top of the contents (pushing through a packed vessel jams the tool), at most
    # just over the rim
    depth = min(max(floor + 0.025, _contents_top(drv, over) + 0.003), rim + MIX_RIM_SLACK - 0.008)
    radius = 0.45 * min(over.inner)
    drv.goto_above(c)
    start = np.array([c[0] + radius, c[1], depth]) + offset
    drv.move_to((start[0], start[1], TRAVEL_Z))
    drv.move_to(start, speed=0.3)
    centre = drv.d.xpos[vessel.body].copy()  # the sweep is measured round where the vessel stood
    samples = [0, 0]  # inside, total
    sweep = [0.0, None]

    def watch() -> None:
        p = tip()
        samples[1] += 1
        if drv.inside(vessel, p, above=MIX_RIM_SLACK):
            samples[0] += 1
        a = math.atan2(p[1] - centre[1], p[0] - centre[0])
        if sweep[1] is not None:
            da = (a - sweep[1] + math.pi) % (2 * math.pi) - math.pi
            sweep[0] += da
        sweep[1] = a

    n_seg = 12 * MIX_TURNS
    for k in range(1, n_seg + 1):
        a = 2 * math.pi * k / 12
        p = np.array([c[0] + radius * math.cos(a), c[1] + radius * math.sin(a), depth]) + offset
        drv.move_to(p, speed=0.35, monitor=watch)
    drv.move_to((drv.pos[0], drv.pos[1], TRAVEL_Z))
    if tool is not None:
        drv.move_to(drv.pos, (1, 0, 0, 0))
        drv.put_back(tool)
    share = samples[0] / samples[1] if samples[1] else 0.0
    turns = abs(sweep[0]) / (2 * math.pi)
    ok = share >= MIX_INSIDE and abs(sweep[0]) >= MIX_SWEEP
    who = tool.label if tool is not None else "gripper"
    return Check(
        ok,
        f"{who} tip inside {vessel.label} {share:.0%} of the circling (need {MIX_INSIDE:.0%}), "
        f"{turns:.2f} turns",
        share,
        MIX_INSIDE,
    )


def _contents_top(drv: Driver, vessel: SceneObject) -> float:
    """Top of whatever lies in ``vessel`` now (its floor when empty)."""
    top = float(drv.d.xpos[vessel.body][2] - vessel.spec.size[2] + 2 * vessel.spec.wall)
    for so in drv.scene.objects.values():
        if so.label == vessel.label:
            continue
        if so.body >= 0 and so.free and drv.inside(vessel, drv.d.xpos[so.body]):
            top = max(top, drv.top_z(so))
        for b in so.particles:
            if drv.inside(vessel, drv.d.xpos[b]):
                top = max(top, float(drv.d.xpos[b][2]))
    return top


def switch(drv: Driver, roles: Roles, aim: str | None) -> Check:
    sc = drv.scene
    on = roles.switch_on
    app = sc.objects[roles.target] if roles.target else None
    if app is None or app.knob_site is None or app.knob_qpos is None:
        return Check(False, "switch: no knob")
    over = _aimed(drv, roles, aim, roles.target)
    assert over is not None
    p = drv.d.site_xpos[over.knob_site].copy() if over.knob_site is not None else drv.site_pos(over)
    drv.goto_above(p, quat=(1, 0, 0, 0))
    drv.move_to(p)
    grasped = drv.grasp(app.knob_site, app.knob_eq)
    angle = float(drv.d.qpos[app.knob_qpos])
    goal = KNOB_ON if on else 0.0
    drv.move_to(p, _quat_about((0, 0, 1), goal - angle))
    drv.release()
    drv.move_to((p[0], p[1], TRAVEL_Z), (1, 0, 0, 0))
    drv.dwell(0.05)
    a = float(drv.d.qpos[app.knob_qpos])
    note = "" if grasped else " (knob not grasped)"
    if on:
        return Check(
            a >= SWITCH_ON_MIN, f"knob angle {a:.2f} rad, need ≥ {SWITCH_ON_MIN}{note}", a, SWITCH_ON_MIN
        )
    return Check(
        a <= SWITCH_OFF_MAX, f"knob angle {a:.2f} rad, need ≤ {SWITCH_OFF_MAX}{note}", a, SWITCH_OFF_MAX
    )


def generic(drv: Driver, roles: Roles, aim: str | None) -> Check:
    sc = drv.scene
    subj = sc.obj(roles.subject) if roles.subject else None
    if subj is None:
        # nothing of the unit is in the scene: approach the table centre and dwell
        drv.move_to((0.0, 0.0, TRAVEL_Z))
        drv.dwell(0.3)
        return Check(True, "no body of this unit is in the scene: approached and dwelt")
    over = _aimed(drv, roles, aim, roles.subject)
    assert over is not None
    p = drv.site_pos(over) + np.array([0, 0, 0.02])
    goal = drv.site_pos(subj) + np.array([0, 0, 0.02])
    drv.goto_above(p, quat=(1, 0, 0, 0))
    drv.move_to(p)
    best = [math.inf]

    def watch() -> None:
        best[0] = min(best[0], float(np.linalg.norm(drv.d.site_xpos[sc.gripper_site] - goal)))

    drv.dwell(0.3, monitor=watch)
    drv.move_to((p[0], p[1], TRAVEL_Z))
    ok = best[0] <= APPROACH_TOL
    return Check(
        ok, f"gripper came {best[0]:.3f} m from {subj.label} (≤ {APPROACH_TOL})", best[0], APPROACH_TOL
    )


_PRIMITIVES: dict[str, Callable[[Driver, Roles, str | None], Check]] = {
    CARRY: carry,
    POUR: pour,
    CUT: cut,
    MIX: mix,
    SWITCH: switch,
    GENERIC: generic,
}

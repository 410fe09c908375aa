"""Build and compile the scene of a tree with ``mujoco.MjSpec``.

Layout (deterministic: the same units, kitchen and utensils give the same compiled model, checked by
``SceneBuilt.model_sha256``):

* a static table whose top is the plane ``z = 0``;
* one body per label of :func:`executor.scene.layout.scene_labels`, drawn as its kind says
  (:mod:`executor.scene.kinds`, :mod:`executor.scene.bodies`). Labels that are not held by another
  stand on a square grid of :data:`SPACING` metre slots; a held label starts on its holder's floor (or
  top, for an appliance or a sheet), several side by side and then in layers;
* liquids and powders are :data:`~executor.scene.bodies.PARTICLES` small spheres in the vessel that
  holds them (a piece when no vessel holds them);
* labels a unit makes are parked under the table, asleep and colliding with nothing, until that unit
  succeeds (:func:`executor.scene.appear`); so are the pieces an object becomes when it is cut;
* a mocap gripper that does not collide (its ``finger`` collides only when the gripper is itself the
  tool); it grasps through one weld equality per graspable body (and one per knob), all inactive at the
  start, toggled at run time by ``executor.motion``.

Physics: 3 ms timestep (the run's default; 2 ms gave the same outcomes on the course goals at 2/3 of
the speed), Newton solver, elliptic cones, ``implicitfast`` integrator, no thread pool, sleeping
islands enabled with a 1 cm/s tolerance (a fixed setting: sleep on vs off gives different trajectories,
and resting bodies then cost almost nothing), angles in radians (``spec.compiler.degree = False``).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from executor.events import BodyInfo
from executor.scene import bodies as B
from executor.scene.index import PIECES, index_objects, piece_spec
from executor.scene.kinds import (
    APPLIANCE,
    FIXTURE,
    GENERIC,
    INGREDIENT,
    PARTICLE,
    KindSpec,
    classify,
)
from executor.scene.layout import depth_order, first_objects, holders, made_labels, scene_labels
from executor.scene.model import Scene, SceneObject, model_digest, set_collision
from foon.model import FoonObject, FunctionalUnit

SPACING = 0.4  # metres between slot centres
GRIPPER_HOME = (-0.35, -0.35, 0.45)
PARK_Z = -0.6  # parked bodies wait on a shelf this far under the table top
PARK_Y = -1.0
PARK_GAP = 0.02  # m between parked bodies
GRIPPER_RADIUS = 0.015
FINGER = (0.006, 0.006, 0.03)  # half sizes of the finger below the grip point
FINGER_GROUP = (7, 7)  # touches solids and knob levers (bit 4)
#: m/s: an island sleeps when its fastest point is slower than this (MuJoCo's 1 mm/s kept piles of
#: particles awake, jittering at a few mm/s, for whole runs: 2-3x slower; a held body never sleeps)
SLEEP_TOLERANCE = 0.01


@dataclass(frozen=True)
class _Plan:
    """What the builder decided before adding bodies: kinds, holders, made labels, positions."""

    names: list[str]
    specs: dict[str, KindSpec]
    holder: dict[str, str]
    made: dict[str, FoonObject]
    starts: Mapping[str, FoonObject]
    cut: frozenset[str]  # labels that get pieces


def build_scene(
    units: Sequence[FunctionalUnit],
    kitchen: Sequence[FoonObject] = (),
    utensils: Iterable[str] = (),
    *,
    timestep: float = 0.003,
    labels: Sequence[str] | None = None,
    cut_labels: Iterable[str] = (),
    kinds_of: Mapping[str, str] | None = None,
) -> Scene:
    """Build and compile the scene for ``units`` (or for ``labels`` when given, e.g. in benchmarks).

    ``cut_labels``: labels that a unit cuts (they get pieces); :func:`executor.motion.families.cut_labels`
    finds them in a tree. ``kinds_of``: the FOON label each scene label is an instance of (``bowl #2`` →
    ``bowl``, see :mod:`foon.binding`), for its kind; a label it does not name is its own."""
    plan = _plan(units, kitchen, utensils, labels, cut_labels, kinds_of or {})
    spec = _new_spec(timestep)
    centre, half, slots = _slots(plan)
    infos = _add_fixed(spec, centre, half)
    names = {lab: f"obj{i:03d}_{_slug(lab)}" for i, lab in enumerate(plan.names)}
    homes, parking = _add_bodies(spec, plan, names, slots, infos)
    _add_shelf(spec, parking)
    _add_welds(spec, plan, names)
    model = spec.compile()
    collide = _park_collisions(model, plan, names)
    data = mujoco.MjData(model)
    objects = index_objects(model, plan.names, plan.specs, plan.made, plan.cut, names, homes)
    _initial_knobs(data, objects, plan.starts)
    mujoco.mj_forward(model, data)
    staging = _staging(plan, objects, slots, (centre, half))
    unknown = tuple(lab for lab in plan.names if plan.specs[lab].kind == GENERIC)
    pose_ids = np.array([model.body(b.name).id for b in infos], dtype=np.int64)
    return Scene(
        model=model,
        data=data,
        objects=objects,
        bodies=tuple(infos),
        pose_bodies=pose_ids,
        gripper_body=model.body("gripper").id,
        gripper_mocap=int(model.body_mocapid[model.body("gripper").id]),
        gripper_site=model.site("grip").id,
        gripper_geom=model.geom("gripper_geom").id,
        finger_geom=model.geom("gripper_finger").id,
        unknown_labels=unknown,
        model_sha256=model_digest(model),
        staging=staging,
        collide=collide,
        present={lab for lab in plan.names if lab not in plan.made},
        holders=dict(plan.holder),
        slots=dict(slots),
        park={model.body(n).id: p for n, p in parking.at.items()},
    )


def _staging(
    plan: _Plan,
    objects: Mapping[str, SceneObject],
    slots: Mapping[str, tuple[float, float]],
    table: tuple[tuple[float, float], tuple[float, float]],
) -> dict[str, tuple[float, float]]:
    """The free table spot of every label (where it is set down when nothing holds it): half a slot
    diagonally from its grid slot, from its home when it has none, or, made inside a made holder, from
    the slot of its outermost holder (:func:`_free_diagonal`)."""
    base = {lab: (so.home[0], so.home[1]) for lab, so in objects.items()}
    base.update(slots)
    for lab in plan.made:
        if lab not in slots:  # made inside a made holder: the table spot of its outermost holder
            h = lab
            while h in plan.holder:
                h = plan.holder[h]
            base[lab] = slots.get(h, (0.0, 0.0))
    staging = {lab: (x + SPACING / 2, y + SPACING / 2) for lab, (x, y) in base.items()}
    fixed = [so for so in objects.values() if so.kind in (APPLIANCE, FIXTURE)]
    for lab in base:
        so = objects[lab]
        if so.kind in (APPLIANCE, FIXTURE) or not _overlaps_any(staging[lab], so, fixed):
            continue
        # the body at its slot and what is set down at the other spots are in the way too
        others = [(*slots[k], o) for k, o in objects.items() if k != lab and k in slots]
        others += [(x, y, objects[k]) for k, (x, y) in staging.items() if k != lab]
        spot = _free_spot(base[lab], so, fixed, others, table)
        if spot is not None:
            staging[lab] = spot
    return staging


def _overlaps_any(
    p: tuple[float, float],
    so: SceneObject,
    fixed: Sequence[SceneObject],
    others: Sequence[tuple[float, float, SceneObject]] = (),
) -> bool:
    """Would ``so`` set down at ``p`` overlap the footprint of an appliance or fixture (which never
    moves), or of one of ``others`` (at x, y)? The spot half a slot from a pan's slot lay 8 cm over the
    stove of the next slot: the pan put back there leant on the stove's edge and what was set on the
    stove next rested on the pan (official 0045 cook pork chops)."""
    hx, hy = so.spec.size[0], so.spec.size[1]
    at = [(f.home[0], f.home[1], f) for f in fixed] + list(others)
    return any(abs(p[0] - x) < hx + o.spec.size[0] and abs(p[1] - y) < hy + o.spec.size[1] for x, y, o in at)


def _free_spot(
    at: tuple[float, float],
    so: SceneObject,
    fixed: Sequence[SceneObject],
    others: Sequence[tuple[float, float, SceneObject]],
    table: tuple[tuple[float, float], tuple[float, float]],
) -> tuple[float, float] | None:
    """The spot nearest to ``at`` on the half-slot grid round it (the four diagonals first, then
    further out, up to three half slots) on the table where ``so`` overlaps no appliance or fixture, no
    body at its slot and nothing set down at its own spot (None: there is none)."""
    d = SPACING / 2
    (cx, cy), (tx, ty) = table
    hx, hy = so.spec.size[0], so.spec.size[1]
    steps = sorted(
        ((i, j) for i in range(-3, 4) for j in range(-3, 4) if (i, j) != (0, 0)),
        key=lambda ij: (ij[0] % 2 == 0 or ij[1] % 2 == 0, ij[0] ** 2 + ij[1] ** 2, -ij[0], -ij[1]),
    )
    for i, j in steps:
        p = (at[0] + i * d, at[1] + j * d)
        if abs(p[0] - cx) > tx - hx or abs(p[1] - cy) > ty - hy:
            continue
        if not _overlaps_any(p, so, fixed, others):
            return p
    return None


def _plan(
    units: Sequence[FunctionalUnit],
    kitchen: Sequence[FoonObject],
    utensils: Iterable[str],
    labels: Sequence[str] | None,
    cut_labels: Iterable[str],
    kinds_of: Mapping[str, str],
) -> _Plan:
    utensil_set = frozenset(utensils)
    names = list(labels) if labels is not None else scene_labels(units)
    specs = {lab: classify(kinds_of.get(lab, lab), utensil_set) for lab in names}
    starts = dict(first_objects(names, kitchen, units))
    made = made_labels(names, kitchen, units) if labels is None else {}
    holder = holders(names, specs, starts, made)
    for lab, s in list(specs.items()):
        if s.kind == PARTICLE and lab not in holder:  # a loose liquid/powder: a small piece
            specs[lab] = KindSpec(INGREDIENT, (0.02, 0.02, 0.012), s.rgba, s.rule + ", loose", s.wall)
    cut = frozenset(lab for lab in cut_labels if lab in specs and specs[lab].kind == INGREDIENT)
    return _Plan(depth_order(names, holder), specs, holder, made, starts, cut)


def _new_spec(timestep: float) -> mujoco.MjSpec:
    spec = mujoco.MjSpec()
    spec.modelname = "foon_scene"
    spec.compiler.degree = False
    spec.option.timestep = timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.solver = mujoco.mjtSolver.mjSOL_NEWTON
    spec.option.enableflags |= int(mujoco.mjtEnableBit.mjENBL_SLEEP)
    spec.option.sleep_tolerance = SLEEP_TOLERANCE
    spec.visual.quality.offsamples = 0  # no MSAA: camera frames are much cheaper
    spec.visual.quality.shadowsize = 0
    return spec


def _slots(plan: _Plan) -> tuple[tuple[float, float], tuple[float, float], dict[str, tuple[float, float]]]:
    """Table centre, table half size and the grid slot of every label that no other holds (a made
    label keeps its slot free: it appears there when nothing holds it)."""
    slotted = [lab for lab in plan.names if lab not in plan.holder]
    cols = max(1, math.ceil(math.sqrt(len(slotted) + 1)))
    slots = {lab: ((k % cols) * SPACING, (k // cols) * SPACING) for k, lab in enumerate(slotted)}
    rows = max(1, math.ceil((len(slotted) + 1) / cols))
    half = ((cols * SPACING) / 2 + 0.3, (rows * SPACING) / 2 + 0.3)
    centre = ((cols - 1) * SPACING / 2, (rows - 1) * SPACING / 2)
    return centre, half, slots


def _add_fixed(spec: mujoco.MjSpec, centre: tuple[float, float], half: tuple[float, float]) -> list[BodyInfo]:
    """The table, the light and the mocap gripper (a ghost sphere and a finger that is off by default)."""
    table = spec.worldbody.add_body(name="table", pos=[centre[0], centre[1], -0.02])
    table.add_geom(
        name="table_top",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[half[0], half[1], 0.02],
        rgba=[0.55, 0.42, 0.30, 1],
        contype=B.TABLE[0],
        conaffinity=B.TABLE[1],
        friction=[0.8, 0.01, 0.001],
    )
    spec.worldbody.add_light(pos=[centre[0], centre[1] - 1.0, 2.5], dir=[0, 0.4, -1])
    gripper = spec.worldbody.add_body(name="gripper", mocap=True, pos=list(GRIPPER_HOME))
    gripper.add_geom(
        name="gripper_geom",
        type=mujoco.mjtGeom.mjGEOM_SPHERE,
        size=[GRIPPER_RADIUS, 0, 0],
        rgba=[0.1, 0.8, 0.9, 0.8],
        contype=B.GHOST[0],
        conaffinity=B.GHOST[1],
        mass=0.1,
    )
    gripper.add_geom(
        name="gripper_finger",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=list(FINGER),
        pos=[0, 0, 0],
        rgba=[0.1, 0.8, 0.9, 0.8],
        contype=0,
        conaffinity=0,
        mass=0.05,
    )
    gripper.add_site(name="grip", size=[0.005, 0, 0])
    return [
        BodyInfo("table", "", "table", "box", (half[0], half[1], 0.02), (0.55, 0.42, 0.30, 1.0)),
        BodyInfo("gripper", "", "gripper", "sphere", (GRIPPER_RADIUS,), (0.1, 0.8, 0.9, 0.8)),
    ]


def _floor_top(s: KindSpec) -> float:
    """Height of a holder's floor (or top) above its bottom."""
    if s.kind == APPLIANCE or s.flat:
        return 2 * s.size[2]
    return 2 * s.floor


class _Parking:
    """Park positions on the shelf under the table: one slot per parked body, in a row."""

    def __init__(self) -> None:
        self.x = 0.0  # the next free x on the shelf
        self.at: dict[str, tuple[float, float, float]] = {}  # body name -> position

    @property
    def n(self) -> int:
        return len(self.at)

    def take(self, name: str, size: Sequence[float]) -> tuple[float, float, float]:
        pos = (self.x + size[0], PARK_Y, PARK_Z + size[2] + 0.0005)
        self.x += 2 * size[0] + PARK_GAP
        self.at[name] = pos
        return pos


def _add_bodies(
    spec: mujoco.MjSpec,
    plan: _Plan,
    names: Mapping[str, str],
    slots: Mapping[str, tuple[float, float]],
    infos: list[BodyInfo],
) -> tuple[dict[str, tuple[float, float, float]], _Parking]:
    """Every label's bodies, holders first; returns each label's start position (its home) and the
    parking of the bodies that are not there at the start."""
    homes: dict[str, tuple[float, float, float]] = {}
    fill: dict[str, int] = {}  # holder -> how many pieces stand in it so far
    parking = _Parking()
    for lab in plan.names:
        s = plan.specs[lab]
        bname = names[lab]
        parked = lab in plan.made
        if parked:
            pos = parking.take(bname, (B.PARTICLE_RADIUS,) * 3 if s.kind == PARTICLE else s.size)
        elif lab in plan.holder:
            pos = _held_position(plan, lab, homes, fill)
        else:
            x0, y0 = slots[lab]
            pos = (x0, y0, s.size[2] + 0.0005)
        homes[lab] = pos
        if s.kind == PARTICLE:
            _add_particles(spec, plan, lab, bname, pos, infos, parking)
            continue
        B.add_object(spec, bname, s, pos, parked=parked)
        infos.append(BodyInfo(bname, lab, s.kind, "box", s.size, s.rgba))
        if s.kind == APPLIANCE:
            infos.append(
                BodyInfo(bname + "_knob", lab, "appliance", "cylinder", (0.015, 0.01), (0.1, 0.1, 0.1, 1.0))
            )
        if lab in plan.cut:
            if not parked:
                parking.take(bname, s.size)  # where the whole goes once it is in pieces
            ps = piece_spec(s)
            for j in range(PIECES):
                pname = f"{bname}_piece{j}"
                B.add_object(spec, pname, ps, parking.take(pname, ps.size), parked=True)
                # the pieces are recorded like the particles of one object, "<label> pieces" (labelled once)
                infos.append(BodyInfo(pname, f"{lab} pieces", PARTICLE, "box", ps.size, ps.rgba))
    return homes, parking


def _add_shelf(spec: mujoco.MjSpec, parking: _Parking) -> None:
    """The static shelf parked bodies rest on (they collide with it and with each other only)."""
    if not parking.n:
        return
    half_x = parking.x / 2 + 0.05
    shelf = spec.worldbody.add_body(name="park_shelf", pos=[parking.x / 2, PARK_Y, PARK_Z - 0.01])
    shelf.add_geom(
        name="park_shelf_g",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[half_x, 0.15, 0.01],
        rgba=[0.3, 0.3, 0.3, 0.0],
        contype=B.PARKED[0],
        conaffinity=B.PARKED[1],
    )


def _held_position(
    plan: _Plan, lab: str, homes: Mapping[str, tuple[float, float, float]], fill: dict[str, int]
) -> tuple[float, float, float]:
    """Where a held (non-particle) label starts: on its holder's floor, side by side, then in layers."""
    s = plan.specs[lab]
    h = plan.holder[lab]
    hs = plan.specs[h]
    hx, hy, hz = s.size
    x0, y0, z0 = homes[h]
    base = z0 - hs.size[2] + _floor_top(hs)
    if s.kind == PARTICLE:
        return (x0, y0, base + B.particle_radius(hs))
    base += _particle_layers(plan, h)  # solids start on the liquid or powder the holder holds
    k = fill.get(h, 0)
    fill[h] = k + 1
    ix = (hs.size[0] - (0 if hs.kind == APPLIANCE or hs.flat else hs.wall)) - hx - 0.002
    iy = (hs.size[1] - (0 if hs.kind == APPLIANCE or hs.flat else hs.wall)) - hy - 0.002
    step_x = max(0.0, min(ix, hx * 2.05))
    step_y = max(0.0, min(iy, hy * 2.05))
    if hs.kind == APPLIANCE:  # what an appliance holds fits side by side (layout.side_by_side): one
        # along an axis stands in the middle of it (a pot started in the stove's corner, off its zone)
        step_x = step_x if step_x >= hx * 2.05 else 0.0
        step_y = step_y if step_y >= hy * 2.05 else 0.0
    col, row, layer = (k % 3) - 1, ((k // 3) % 3) - 1, k // 9
    return (x0 + col * step_x, y0 + row * step_y, base + hz + 0.002 + layer * (2 * hz + 0.002))


def _particle_layers(plan: _Plan, holder: str) -> float:
    """Height of the particle layers :func:`particle_grid` lays on ``holder``'s floor at the start
    (0 when it holds none): solids placed on that floor too would start inside the particles."""
    hs = plan.specs[holder]
    n = sum(
        1
        for lab in plan.names
        if plan.holder.get(lab) == holder and plan.specs[lab].kind == PARTICLE and lab not in plan.made
    )
    if n == 0 or hs.kind == APPLIANCE or hs.flat:
        return 0.0
    r = B.particle_radius(hs)
    grid = particle_grid(hs, (0.0, 0.0, r), n - 1)  # the last material's grid: the top layer
    return max(z for _, _, z in grid) + r + 0.001


def _add_particles(
    spec: mujoco.MjSpec,
    plan: _Plan,
    lab: str,
    bname: str,
    pos: tuple[float, float, float],
    infos: list[BodyInfo],
    parking: _Parking,
) -> None:
    """A liquid's or powder's spheres: in a grid on its vessel's floor (or parked, one slot each)."""
    s = plan.specs[lab]
    parked = lab in plan.made
    r = B.PARTICLE_RADIUS if parked else B.particle_radius(plan.specs[plan.holder[lab]])
    if parked:
        points = [pos] + [parking.take(f"{bname}_p{j}", (r, r, r)) for j in range(1, B.PARTICLES)]
        parking.at[f"{bname}_p0"] = pos
        del parking.at[bname]
    else:
        points = particle_grid(plan.specs[plan.holder[lab]], pos, _particle_slot(plan, lab))
    for j, p in enumerate(points):
        pname = f"{bname}_p{j}"
        B.add_particle(spec, pname, s.rgba, p, parked=parked, r=r)
        infos.append(BodyInfo(pname, lab, "particle", "sphere", (r,), s.rgba))


def _particle_slot(plan: _Plan, lab: str) -> int:
    """How many particle labels the same vessel holds before ``lab`` (they fill it in turn)."""
    h = plan.holder[lab]
    k = 0
    for other in plan.names:
        if other == lab:
            return k
        if plan.holder.get(other) == h and plan.specs[other].kind == PARTICLE and other not in plan.made:
            k += 1
    return k


def particle_grid(
    hs: KindSpec, floor_centre: Sequence[float], slot: int, count: int = B.PARTICLES
) -> list[tuple[float, float, float]]:
    """``count`` particle centres on the floor of a vessel of kind ``hs`` (floor centre given, the
    ``slot``-th material in it), row by row, then layer by layer."""
    r = B.particle_radius(hs)
    ix, iy = hs.size[0] - hs.wall, hs.size[1] - hs.wall
    per_row = max(1, int((2 * ix) // (2.2 * r)))
    per_layer = max(1, per_row * max(1, int((2 * iy) // (2.2 * r))))
    x0, y0, z0 = floor_centre
    out = []
    for j in range(count):
        n = slot * count + j
        layer, rem = divmod(n, per_layer)
        row, col = divmod(rem, per_row)
        out.append(
            (
                x0 - ix + r * 1.1 + col * 2.2 * r,
                y0 - iy + r * 1.1 + row * 2.2 * r,
                z0 + 0.001 + layer * 2.1 * r,
            )
        )
    return out


def _add_welds(spec: mujoco.MjSpec, plan: _Plan, names: Mapping[str, str]) -> None:
    """Weld equalities (gripper site ↔ object site, or knob site), all inactive."""
    for lab in plan.names:
        s = plan.specs[lab]
        bname = names[lab]
        if s.kind in (PARTICLE, FIXTURE):
            continue
        if s.kind == APPLIANCE:
            B.add_weld(spec, f"grasp_{bname}_knob", f"{bname}_knob_site")
            continue
        B.add_weld(spec, f"grasp_{bname}", f"{bname}_site")
        if lab in plan.cut:
            for j in range(PIECES):
                B.add_weld(spec, f"grasp_{bname}_piece{j}", f"{bname}_piece{j}_site")


def _park_collisions(
    model: mujoco.MjModel, plan: _Plan, names: Mapping[str, str]
) -> dict[int, tuple[int, int]]:
    """Parked geoms collide only with the shelf and each other until they appear; returns their
    collision bits."""
    saved: dict[int, tuple[int, int]] = {}
    parked_bodies: list[int] = []
    for lab in plan.cut:  # the whole of a cut object: its bits are kept for when it is parked
        bid = model.body(names[lab]).id
        for g in np.flatnonzero(model.geom_bodyid == bid):
            saved[int(g)] = (int(model.geom_contype[g]), int(model.geom_conaffinity[g]))
    for lab in plan.names:
        bname = names[lab]
        if lab in plan.made:
            if plan.specs[lab].kind == PARTICLE:
                parked_bodies += [model.body(f"{bname}_p{j}").id for j in range(B.PARTICLES)]
            else:
                parked_bodies.append(model.body(bname).id)
        if lab in plan.cut:
            parked_bodies += [model.body(f"{bname}_piece{j}").id for j in range(PIECES)]
    for bid in parked_bodies:
        for g in np.flatnonzero(model.geom_bodyid == bid):
            g = int(g)
            saved[g] = (int(model.geom_contype[g]), int(model.geom_conaffinity[g]))
            set_collision(model, g, *B.PARKED)
    return saved


def _initial_knobs(
    data: mujoco.MjData, objects: Mapping[str, SceneObject], starts: Mapping[str, FoonObject]
) -> None:
    """Appliances whose start state is ``on`` start with the knob turned on."""
    for lab, so in objects.items():
        o = starts.get(lab)
        if so.knob_qpos is not None and o is not None and "on" in o.plain_states:
            data.qpos[so.knob_qpos] = B.KNOB_ON


def _slug(label: str) -> str:
    return "".join(ch if ch.isalnum() else "_" for ch in label)

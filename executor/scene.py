"""The MuJoCo scene of a run, built with ``mujoco.MjSpec`` from the objects a task tree touches.

Layout (deterministic: the same units, kitchen and utensils give the same compiled model, checked by
``SceneBuilt.model_sha256``):

* a static table whose top is the plane ``z = 0`` (and a floor plane below it);
* one body per label that is an **input** of some unit, or the container (``in [X]``) of an input or
  an output, in order of first appearance in the tree, on a square grid of :data:`SPACING` metre slots.
  Labels that only appear as outputs (``smoothie``) get no body: physically they are the contents of
  their container;
* containers are open vessels (a floor and four walls; the walls sit on the floor and do not collide
  with the table), utensils thin free boxes, appliances static boxes with a knob on a vertical hinge,
  ingredients small free boxes, liquids and powders :data:`PARTICLES` small spheres inside the vessel
  that holds them in the kitchen (a piece when no such vessel is in the scene), unknown labels grey boxes;
* a piece that is ``in [X]`` in the kitchen starts on the floor of ``X``;
* a mocap gripper that does not collide; it grasps through one weld equality per graspable body (and one
  per knob), all inactive at the start, toggled at run time by ``executor.primitives``.

Physics: Newton solver, elliptic cones, ``implicitfast`` integrator, no thread pool, sleeping islands
enabled (a fixed setting — sleep on vs off gives different trajectories, and resting bodies then cost
almost nothing), angles in radians (``spec.compiler.degree = False``). Masses are chosen for the
primitives to work: heavy vessel floors (a stirring tool does not drag the bowl), steel-dense tools
(the weld's force scales with the held body's mass, so a tool pushes light food aside rather than
being deflected by it), particles with rolling friction (a settled heap stops rolling and sleeps).
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # headless: never a window (must precede the mujoco import)

import hashlib
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np

from executor.events import BodyInfo
from executor.kinds import APPLIANCE, CONTAINER, GENERIC, PARTICLE, UTENSIL, KindSpec, classify
from foon.model import FoonObject, FunctionalUnit

SPACING = 0.4  # metres between slot centres
PARTICLES = 6  # spheres per liquid / powder
PARTICLE_RADIUS = 0.011
PARTICLE_ROLL = 0.002  # m: rolling friction (condim 6), so a settled heap stops rolling and can sleep
KNOB_ON = 1.5  # rad: the knob angle an appliance is switched to
KNOB_RANGE = (0.0, 1.75)
GRIPPER_HOME = (-0.35, -0.35, 0.45)
VESSEL_DENSITY = 6000.0  # kg/m³ of a vessel's floor: a heavy base, so a stirring tool does not drag it
PIECE_DENSITY = 500.0  # food pieces
TOOL_DENSITY = 8000.0  # steel: a held tool outweighs the food it pushes (the weld's force scales with it)
WELD_TIMECONST = 0.004  # s: a stiff grasp (2 × the timestep), so a tool pushes food aside

# collision groups: walls never touch the table (fewer contacts); everything else touches everything
_TABLE = (1, 1)
_WALL = (2, 2)
_SOLID = (3, 3)
_GHOST = (0, 0)


@dataclass(frozen=True)
class SceneObject:
    """One label's body (or, for a liquid/powder in a vessel, its particles).

    ``body`` is -1 for a material drawn only as particles. ``eq`` is the weld equality that grasps the
    body (None when it cannot be grasped: static appliances, particles). ``knob_*`` are set for appliances.
    """

    label: str
    spec: KindSpec
    body: int
    body_name: str
    site: int
    eq: int | None
    geoms: tuple[int, ...]
    home: tuple[float, float, float]
    particles: tuple[int, ...] = ()  # particle body ids
    particle_geoms: tuple[int, ...] = ()
    knob_body: int | None = None
    knob_site: int | None = None
    knob_eq: int | None = None
    knob_qpos: int | None = None

    @property
    def kind(self) -> str:
        return self.spec.kind

    @property
    def free(self) -> bool:
        return self.eq is not None

    @property
    def inner(self) -> tuple[float, float]:
        """Inner half widths of a container (the outer ones for anything else)."""
        hx, hy, _ = self.spec.size
        if self.kind == CONTAINER:
            return (hx - self.spec.wall, hy - self.spec.wall)
        return (hx, hy)


@dataclass
class Scene:
    """The compiled scene: model, data and the label → body map. ``model_sha256`` digests the model."""

    model: mujoco.MjModel
    data: mujoco.MjData
    objects: dict[str, SceneObject]
    bodies: tuple[BodyInfo, ...]
    pose_bodies: np.ndarray  # body ids in the order of ``bodies``
    gripper_body: int
    gripper_mocap: int
    gripper_site: int
    gripper_geom: int
    unknown_labels: tuple[str, ...]
    model_sha256: str
    staging: dict[str, tuple[float, float]] = field(default_factory=dict)  # free table spot per label

    def obj(self, label: str) -> SceneObject | None:
        return self.objects.get(label)


def scene_labels(units: Iterable[FunctionalUnit]) -> list[str]:
    """Labels that get a body: inputs, and the containers named by inputs and outputs (first appearance)."""
    seen: dict[str, None] = {}
    for u in units:
        for o in u.inputs:
            seen.setdefault(o.label, None)
            if o.container:
                seen.setdefault(o.container, None)
        for o in u.outputs:
            if o.container:
                seen.setdefault(o.container, None)
    return list(seen)


def build_scene(
    units: Sequence[FunctionalUnit],
    kitchen: Sequence[FoonObject] = (),
    utensils: Iterable[str] = (),
    *,
    timestep: float = 0.002,
    labels: Sequence[str] | None = None,
) -> Scene:
    """Build and compile the scene for ``units`` (or for ``labels`` when given, e.g. in benchmarks)."""
    utensil_set = frozenset(utensils)
    names = list(labels) if labels is not None else scene_labels(units)
    specs = {lab: classify(lab, utensil_set) for lab in names}
    first = _first_objects(names, kitchen, units)
    # where liquids/powders and pieces start: inside the vessel that holds them, if it is in the scene
    holder: dict[str, str] = {}
    for lab in names:
        o = first.get(lab)
        c = o.container if o is not None else None
        if c and c in specs and specs[c].kind == CONTAINER and c != lab:
            holder[lab] = c
    for lab, s in list(specs.items()):
        if s.kind == PARTICLE and lab not in holder:  # a loose liquid/powder: a small piece
            specs[lab] = KindSpec("ingredient", (0.02, 0.02, 0.012), s.rgba, s.rule + ", loose", s.wall)

    spec = mujoco.MjSpec()
    spec.modelname = "foon_scene"
    spec.compiler.degree = False
    spec.option.timestep = timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.solver = mujoco.mjtSolver.mjSOL_NEWTON
    spec.option.enableflags |= int(mujoco.mjtEnableBit.mjENBL_SLEEP)
    spec.visual.quality.offsamples = 0  # no MSAA: camera frames are much cheaper
    spec.visual.quality.shadowsize = 0

    slotted = [lab for lab in names if lab not in holder]
    cols = max(1, math.ceil(math.sqrt(len(slotted) + 1)))
    slots: dict[str, tuple[float, float]] = {}
    for k, lab in enumerate(slotted):
        slots[lab] = ((k % cols) * SPACING, (k // cols) * SPACING)
    rows = max(1, math.ceil((len(slotted) + 1) / cols))
    half_x = (cols * SPACING) / 2 + 0.3
    half_y = (rows * SPACING) / 2 + 0.3
    centre = ((cols - 1) * SPACING / 2, (rows - 1) * SPACING / 2)

    table = spec.worldbody.add_body(name="table", pos=[centre[0], centre[1], -0.02])
    table.add_geom(
        name="table_top",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[half_x, half_y, 0.02],
        rgba=[0.55, 0.42, 0.30, 1],
        contype=_TABLE[0],
        conaffinity=_TABLE[1],
        friction=[0.8, 0.01, 0.001],
    )
    spec.worldbody.add_light(pos=[centre[0], centre[1] - 1.0, 2.5], dir=[0, 0.4, -1])

    gripper = spec.worldbody.add_body(name="gripper", mocap=True, pos=list(GRIPPER_HOME))
    gripper.add_geom(
        name="gripper_geom",
        type=mujoco.mjtGeom.mjGEOM_SPHERE,
        size=[0.015, 0, 0],
        rgba=[0.1, 0.8, 0.9, 0.8],
        contype=_GHOST[0],
        conaffinity=_GHOST[1],
        mass=0.1,
    )
    gripper.add_site(name="grip", size=[0.005, 0, 0])

    body_names: dict[str, str] = {}
    infos: list[BodyInfo] = [
        BodyInfo("table", "", "table", "box", (half_x, half_y, 0.02), (0.55, 0.42, 0.30, 1.0)),
        BodyInfo("gripper", "", "gripper", "sphere", (0.015,), (0.1, 0.8, 0.9, 0.8)),
    ]
    inside_count: dict[str, int] = {}
    homes: dict[str, tuple[float, float, float]] = {}
    for idx, lab in enumerate(names):
        s = specs[lab]
        bname = f"obj{idx:03d}_{_slug(lab)}"
        body_names[lab] = bname
        hx, hy, hz = s.size
        if s.kind == PARTICLE:
            continue  # placed after its holder, below
        if lab in holder:
            h = holder[lab]
            hs = specs[h]
            k = inside_count.get(h, 0)
            inside_count[h] = k + 1
            x0, y0 = slots[h]
            ix = hs.size[0] - hs.wall - hx - 0.002
            dx = ((k % 3) - 1) * max(0.0, min(ix, hx * 2.05))
            pos = (x0 + dx, y0, 2 * hs.wall + hz + 0.002 + (k // 3) * 2 * hz)
        else:
            x0, y0 = slots[lab]
            pos = (x0, y0, hz + 0.0005)
        homes[lab] = pos
        _add_object(spec, bname, s, pos)
        infos.append(BodyInfo(bname, lab, s.kind, "box", (hx, hy, hz), s.rgba))
        if s.kind == APPLIANCE:
            infos.append(
                BodyInfo(bname + "_knob", lab, "appliance", "cylinder", (0.015, 0.01), (0.1, 0.1, 0.1, 1.0))
            )
    for lab in names:
        s = specs[lab]
        if s.kind != PARTICLE:
            continue
        h = holder[lab]
        hs = specs[h]
        k0 = inside_count.get(h, 0) * PARTICLES
        inside_count[h] = inside_count.get(h, 0) + 1
        x0, y0 = slots[h]
        ix, iy = hs.size[0] - hs.wall, hs.size[1] - hs.wall
        r = PARTICLE_RADIUS
        per_row = max(1, int((2 * ix) // (2.2 * r)))
        per_layer = max(1, per_row * max(1, int((2 * iy) // (2.2 * r))))
        homes[lab] = (x0, y0, 2 * hs.wall + r)
        for j in range(PARTICLES):
            n = k0 + j
            layer, rem = divmod(n, per_layer)
            row, col = divmod(rem, per_row)
            px = x0 - ix + r * 1.1 + col * 2.2 * r
            py = y0 - iy + r * 1.1 + row * 2.2 * r
            pz = 2 * hs.wall + r + 0.001 + layer * 2.1 * r
            pname = f"{body_names[lab]}_p{j}"
            pb = spec.worldbody.add_body(name=pname, pos=[px, py, pz])
            pb.add_freejoint()
            pb.add_geom(
                name=pname + "_g",
                type=mujoco.mjtGeom.mjGEOM_SPHERE,
                size=[r, 0, 0],
                rgba=list(s.rgba),
                contype=_SOLID[0],
                conaffinity=_SOLID[1],
                density=800,
                condim=6,
                friction=[0.3, 0.005, PARTICLE_ROLL],
            )
            infos.append(BodyInfo(pname, lab, "particle", "sphere", (r,), s.rgba))

    # weld equalities: gripper site <-> object site (and knob site), inactive
    for lab in names:
        s = specs[lab]
        bname = body_names[lab]
        if s.kind == PARTICLE:
            continue
        if s.kind == APPLIANCE:
            _weld(spec, f"grasp_{bname}_knob", f"{bname}_knob_site")
        else:
            _weld(spec, f"grasp_{bname}", f"{bname}_site")

    model = spec.compile()
    data = mujoco.MjData(model)
    digest = model_digest(model)

    objects: dict[str, SceneObject] = {}
    for lab in names:
        s = specs[lab]
        bname = body_names[lab]
        if s.kind == PARTICLE:
            pids = tuple(model.body(f"{bname}_p{j}").id for j in range(PARTICLES))
            pgeoms = tuple(model.geom(f"{bname}_p{j}_g").id for j in range(PARTICLES))
            objects[lab] = SceneObject(lab, s, -1, bname, -1, None, (), homes[lab], pids, pgeoms)
            continue
        bid = model.body(bname).id
        geoms = tuple(int(g) for g in np.flatnonzero(model.geom_bodyid == bid))
        if s.kind == APPLIANCE:
            kb = model.body(bname + "_knob").id
            jid = model.joint(bname + "_knob_hinge").id
            objects[lab] = SceneObject(
                lab,
                s,
                bid,
                bname,
                model.site(bname + "_site").id,
                None,
                geoms,
                homes[lab],
                knob_body=kb,
                knob_site=model.site(bname + "_knob_site").id,
                knob_eq=model.equality(f"grasp_{bname}_knob").id,
                knob_qpos=int(model.jnt_qposadr[jid]),
            )
        else:
            objects[lab] = SceneObject(
                lab,
                s,
                bid,
                bname,
                model.site(bname + "_site").id,
                model.equality(f"grasp_{bname}").id,
                geoms,
                homes[lab],
            )

    # initial knob angles from the kitchen ("on" states)
    for lab, so in objects.items():
        o = first.get(lab)
        if so.knob_qpos is not None and o is not None and "on" in o.plain_states:
            data.qpos[so.knob_qpos] = KNOB_ON
    mujoco.mj_forward(model, data)

    staging = {lab: (so.home[0] + SPACING / 2, so.home[1] + SPACING / 2) for lab, so in objects.items()}
    unknown = tuple(lab for lab in names if specs[lab].kind == GENERIC)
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
        unknown_labels=unknown,
        model_sha256=digest,
        staging=staging,
    )


def model_digest(model: mujoco.MjModel) -> str:
    """sha256 of the compiled model as ``mj_saveModel`` writes it."""
    buf = np.zeros(mujoco.mj_sizeModel(model), dtype=np.uint8)
    mujoco.mj_saveModel(model, None, buf)
    return hashlib.sha256(buf.tobytes()).hexdigest()


def _first_objects(
    names: Sequence[str], kitchen: Sequence[FoonObject], units: Sequence[FunctionalUnit]
) -> Mapping[str, FoonObject]:
    """The object each label starts as: the kitchen object the tree first uses (a label whose first
    appearance in the tree is as an input), else the label's first kitchen entry, else its first input."""
    in_kitchen = set(kitchen)
    first: dict[str, FoonObject] = {}
    made: set[str] = set()
    for u in units:
        for o in u.inputs:
            if o.label not in made and o in in_kitchen:
                first.setdefault(o.label, o)
        made.update(o.label for o in u.outputs)
    for o in kitchen:
        first.setdefault(o.label, o)
    for u in units:
        for o in u.inputs:
            first.setdefault(o.label, o)
    return {lab: first[lab] for lab in names if lab in first}


def _slug(label: str) -> str:
    return "".join(ch if ch.isalnum() else "_" for ch in label)


def _box(
    body: mujoco.MjsBody,
    name: str,
    size: Sequence[float],
    pos: Sequence[float],
    rgba: Sequence[float],
    group: tuple[int, int],
    density: float = 1000.0,
) -> None:
    body.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=list(size),
        pos=list(pos),
        rgba=list(rgba),
        contype=group[0],
        conaffinity=group[1],
        friction=[0.8, 0.01, 0.001],
        density=density,
    )


def _add_object(spec: mujoco.MjSpec, name: str, s: KindSpec, pos: Sequence[float]) -> None:
    hx, hy, hz = s.size
    if s.kind == APPLIANCE:
        b = spec.worldbody.add_body(name=name, pos=list(pos))
        _box(b, name + "_g", (hx, hy, hz), (0, 0, 0), s.rgba, _SOLID)
        b.add_site(name=name + "_site", pos=[0, 0, hz], size=[0.005, 0, 0])
        knob = b.add_body(name=name + "_knob", pos=[0, -0.6 * hy, hz + 0.01])
        knob.add_joint(
            name=name + "_knob_hinge",
            type=mujoco.mjtJoint.mjJNT_HINGE,
            axis=[0, 0, 1],
            range=list(KNOB_RANGE),
            limited=mujoco.mjtLimited.mjLIMITED_TRUE,
            damping=0.05,
            armature=0.0005,
        )
        knob.add_geom(
            name=name + "_knob_g",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[0.015, 0.01, 0],
            rgba=[0.1, 0.1, 0.1, 1],
            contype=_GHOST[0],
            conaffinity=_GHOST[1],
            mass=0.02,
        )
        knob.add_geom(
            name=name + "_knob_mark",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.012, 0.003, 0.011],
            pos=[0.006, 0, 0],
            rgba=[0.95, 0.95, 0.95, 1],
            contype=_GHOST[0],
            conaffinity=_GHOST[1],
            mass=0.001,
        )
        knob.add_site(name=name + "_knob_site", pos=[0, 0, 0.01], size=[0.004, 0, 0])
        return
    b = spec.worldbody.add_body(name=name, pos=list(pos))
    b.add_freejoint()
    if s.kind == CONTAINER:
        w = s.wall
        _box(b, name + "_floor", (hx, hy, w), (0, 0, -hz + w), s.rgba, _SOLID, VESSEL_DENSITY)
        wall_h = (2 * hz - 2 * w) / 2 - 0.0005
        zc = -hz + 2 * w + 0.0005 + wall_h
        _box(b, name + "_wx0", (w, hy, wall_h), (-hx + w, 0, zc), s.rgba, _WALL)
        _box(b, name + "_wx1", (w, hy, wall_h), (hx - w, 0, zc), s.rgba, _WALL)
        _box(b, name + "_wy0", (hx - 2 * w, w, wall_h), (0, -hy + w, zc), s.rgba, _WALL)
        _box(b, name + "_wy1", (hx - 2 * w, w, wall_h), (0, hy - w, zc), s.rgba, _WALL)
    else:
        density = TOOL_DENSITY if s.kind == UTENSIL else PIECE_DENSITY
        _box(b, name + "_g", (hx, hy, hz), (0, 0, 0), s.rgba, _SOLID, density)
    b.add_site(name=name + "_site", pos=[0, 0, hz], size=[0.005, 0, 0])


def _weld(spec: mujoco.MjSpec, name: str, site: str) -> None:
    spec.add_equality(
        name=name,
        type=mujoco.mjtEq.mjEQ_WELD,
        objtype=mujoco.mjtObj.mjOBJ_SITE,
        name1="grip",
        name2=site,
        active=False,
        solref=[WELD_TIMECONST, 1.0],
    )

"""The bodies of one label, added to an ``MjSpec``: vessels, sheets, fixtures, appliances with a knob,
tools, food pieces and particles; and the grasp welds.

Masses are chosen for the primitives to work: heavy vessel floors (a stirring tool does not drag the
bowl), steel-dense tools (the weld's force scales with the held body's mass, so a tool pushes light food
aside rather than being deflected by it), particles with rolling friction (a settled heap stops rolling
and sleeps). Container walls sit on the floor and never collide with the table (fewer contacts).
A parked body (a label made later in the run) is initialised asleep and collides with nothing.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco

from executor.scene.kinds import APPLIANCE, CONTAINER, FIXTURE, UTENSIL, KindSpec

PARTICLES = 4  # spheres per liquid / powder (6 cost 1.6-2.5x more per step in a full bowl)
PARTICLE_RADIUS = 0.011
PARTICLE_ROLL = 0.002  # m: rolling friction (condim 6), so a settled heap stops rolling and can sleep
PARTICLE_DENSITY = 800.0
KNOB_ON = 1.5  # rad: the knob angle an appliance is switched to
KNOB_RANGE = (0.0, 1.75)
KNOB_LEVER = 0.03  # m: the knob's lever arm, pushed sideways by the gripper's finger
KNOB_FRONT = 0.035  # m: the knob stands this far in front of the appliance (clear of what is on it)
KNOB_HEIGHT = 0.02  # m above the table
VESSEL_DENSITY = 6000.0  # kg/m³ of a vessel's floor: a heavy base, so a stirring tool does not drag it
PIECE_DENSITY = 500.0  # food pieces
TOOL_DENSITY = 8000.0  # steel: a held tool outweighs the food it pushes (the weld's force scales with it)
WELD_STEPS = 2  # a stiff grasp: weld time constant of 2 timesteps (the stiffest refsafe allows), so a
#: tool pushes food aside
FRICTION = (0.8, 0.01, 0.001)
#: food's surface: a drop of oil or a grain of salt that lands on a slice stays there (it wets or sticks
#: to it); a particle stands for it when it stops rolling within about its diameter. Rolling friction
#: mu_r stops a sphere of radius r rolling at v within v**2 r / (2 (5/7) g mu_r): 0.01 m stops a
#: 1.1 cm particle landing at 0.5 m/s (a spray bottle's stream) within 2 cm, where 0.002 (the
#: particles' own) let it roll 10 cm, off a 10 cm slice. Only particle contacts (condim 6) use it.
FOOD_FRICTION = (0.8, 0.01, 0.01)

# collision groups (contype, conaffinity): walls never touch the table; everything else touches everything
TABLE = (1, 1)
WALL = (2, 2)
SOLID = (3, 3)
GHOST = (0, 0)
PARKED = (8, 8)  # parked bodies and their shelf
#: a particle touches what SOLID touches, and other particles (bit 16): the same pairs as SOLID
PARTICLE_GROUP = (16, 19)
#: a particle that has landed on a surface (a slice, a shrimp, a sheet) is a film on it: it touches
#: only the surfaces it has landed on and the table (their conaffinity gains bit 64 then), so what is
#: put on the surface next lands on the surface, not on the drops: the salt ground onto an oiled
#: shrimp rolled off the drops of oil (course shrimp mango salad FU 84: 1/4 on the shrimp, the rest
#: 6 cm beside it), and cheese put on an oiled slice of bread slid off them (grilled cheese FU 92)
FILM = (64, 64)


def box(
    body: mujoco.MjsBody,
    name: str,
    size: Sequence[float],
    pos: Sequence[float],
    rgba: Sequence[float],
    group: tuple[int, int],
    density: float = 1000.0,
    friction: Sequence[float] = FRICTION,
) -> None:
    body.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=list(size),
        pos=list(pos),
        rgba=list(rgba),
        contype=group[0],
        conaffinity=group[1],
        friction=list(friction),
        density=density,
    )


def add_object(
    spec: mujoco.MjSpec, name: str, s: KindSpec, pos: Sequence[float], *, parked: bool = False
) -> None:
    """The body (and its geoms and grasp site) of one label at ``pos``."""
    hx, hy, hz = s.size
    if s.kind == APPLIANCE:
        _appliance(spec, name, s, pos)
        return
    b = spec.worldbody.add_body(name=name, pos=list(pos))
    if s.kind != FIXTURE:
        b.add_freejoint()
    if parked:
        b.sleep = mujoco.mjtSleepPolicy.mjSLEEP_INIT
    if s.kind in (CONTAINER, FIXTURE):
        _vessel(b, name, s)
    else:
        tool = s.kind == UTENSIL
        density, friction = (TOOL_DENSITY, FRICTION) if tool else (PIECE_DENSITY, FOOD_FRICTION)
        box(b, name + "_g", (hx, hy, hz), (0, 0, 0), s.rgba, SOLID, density, friction)
    b.add_site(name=name + "_site", pos=[0, 0, hz], size=[0.005, 0, 0])


def _vessel(b: mujoco.MjsBody, name: str, s: KindSpec) -> None:
    """An open vessel (floor and four walls), or a slab for a sheet."""
    hx, hy, hz = s.size
    f = s.floor
    box(b, name + "_floor", (hx, hy, f), (0, 0, -hz + f), s.rgba, SOLID, VESSEL_DENSITY)
    if s.flat:
        return
    # walls ``wall`` thick, so the inside is ``size - wall`` as :class:`~executor.scene.kinds.KindSpec`
    # says (walls twice as thick wedged the particles laid out for that inside against them)
    w = s.wall / 2
    wall_h = (2 * hz - 2 * f) / 2 - 0.0005
    zc = -hz + 2 * f + 0.0005 + wall_h
    box(b, name + "_wx0", (w, hy, wall_h), (-hx + w, 0, zc), s.rgba, WALL)
    box(b, name + "_wx1", (w, hy, wall_h), (hx - w, 0, zc), s.rgba, WALL)
    box(b, name + "_wy0", (hx - 2 * w, w, wall_h), (0, -hy + w, zc), s.rgba, WALL)
    box(b, name + "_wy1", (hx - 2 * w, w, wall_h), (0, hy - w, zc), s.rgba, WALL)


def _appliance(spec: mujoco.MjSpec, name: str, s: KindSpec, pos: Sequence[float]) -> None:
    """A static box with, in front of it, a knob on a vertical hinge whose lever the gripper's finger
    pushes round (the lever collides with the finger only)."""
    hx, hy, hz = s.size
    b = spec.worldbody.add_body(name=name, pos=list(pos))
    box(b, name + "_g", (hx, hy, hz), (0, 0, 0), s.rgba, SOLID)
    b.add_site(name=name + "_site", pos=[0, 0, hz], size=[0.005, 0, 0])
    knob = b.add_body(name=name + "_knob", pos=[0, -hy - KNOB_FRONT, -hz + KNOB_HEIGHT])
    knob.add_joint(
        name=name + "_knob_hinge",
        type=mujoco.mjtJoint.mjJNT_HINGE,
        axis=[0, 0, 1],
        range=list(KNOB_RANGE),
        limited=mujoco.mjtLimited.mjLIMITED_TRUE,
        damping=0.05,
        armature=0.0005,
        frictionloss=0.002,
    )
    knob.add_geom(
        name=name + "_knob_g",
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[0.015, 0.01, 0],
        rgba=[0.1, 0.1, 0.1, 1],
        contype=GHOST[0],
        conaffinity=GHOST[1],
        mass=0.02,
    )
    # the lever: the part the finger pushes (collides with the finger only: group bit 4)
    knob.add_geom(
        name=name + "_knob_mark",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[KNOB_LEVER / 2, 0.003, 0.011],
        pos=[KNOB_LEVER / 2, 0, 0],
        rgba=[0.95, 0.95, 0.95, 1],
        contype=4,
        conaffinity=4,
        mass=0.001,
    )
    knob.add_site(name=name + "_knob_site", pos=[0, 0, 0.01], size=[0.004, 0, 0])


def particle_radius(holder: KindSpec | None) -> float:
    """The particle radius for a vessel: :data:`PARTICLE_RADIUS`, smaller in a narrow one so that four
    fit on each layer (a shot glass holds its particles instead of stacking them out of its mouth)."""
    if holder is None:
        return PARTICLE_RADIUS
    inner = min(holder.size[0], holder.size[1]) - holder.wall
    return max(0.004, min(PARTICLE_RADIUS, inner / 2.4))


def add_particle(
    spec: mujoco.MjSpec,
    name: str,
    rgba: Sequence[float],
    pos: Sequence[float],
    *,
    parked: bool = False,
    r: float = PARTICLE_RADIUS,
) -> None:
    pb = spec.worldbody.add_body(name=name, pos=list(pos))
    pb.add_freejoint()
    if parked:
        pb.sleep = mujoco.mjtSleepPolicy.mjSLEEP_INIT
    pb.add_geom(
        name=name + "_g",
        type=mujoco.mjtGeom.mjGEOM_SPHERE,
        size=[r, 0, 0],
        rgba=list(rgba),
        contype=PARTICLE_GROUP[0],
        conaffinity=PARTICLE_GROUP[1],
        density=PARTICLE_DENSITY,
        condim=6,
        friction=[0.3, 0.005 * r / PARTICLE_RADIUS, PARTICLE_ROLL * r / PARTICLE_RADIUS],
    )


def add_weld(spec: mujoco.MjSpec, name: str, site: str) -> None:
    timeconst = WELD_STEPS * spec.option.timestep
    spec.add_equality(
        name=name,
        type=mujoco.mjtEq.mjEQ_WELD,
        objtype=mujoco.mjtObj.mjOBJ_SITE,
        name1="grip",
        name2=site,
        active=False,
        solref=[timeconst, 1.0],
    )

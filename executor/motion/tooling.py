"""Tool work: ``cut`` (a blade strokes through an object, which becomes pieces) and ``mix`` (a tool stirs
a vessel's contents). Without a tool the gripper's finger is the tool: it collides while it works."""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco
import numpy as np

from executor.motion.checks import (
    CUT_HIT,
    CUT_NEED,
    MIX_KEPT,
    MIX_MOVE,
    PARTICLE_IN_SOURCE,
    PARTICLE_IN_TARGET,
    REST_ABOVE,
    PrimitiveCheck,
    fail,
)
from executor.motion.driver import TRAVEL_Z, Driver, qmul, quat_about
from executor.motion.transfer import contents, contents_particles, half_height
from executor.scene.appear import split
from executor.scene.bodies import PARTICLE_RADIUS
from executor.scene.builder import FINGER_GROUP
from executor.scene.kinds import UTENSIL
from executor.scene.model import SceneObject, set_collision

CUT_STROKES = 3
CUT_DEPTH = 0.008  # m below the object's top that each stroke reaches
MIX_TURNS = 1  # circles round the outside before the spiral in
MIX_STEPS = 8  # points of the path per turn
MIX_RIM_SLACK = 0.02
MIX_REACH = 0.85  # share of the inner half width the stirring path reaches out to
MIX_WALL_GAP = 0.002  # m: the stirring tool's side stays at least this far from the walls
DIP_INTO = 0.004  # m: a tool dipped into matter lying on no vessel goes this far below its top


class Finger:
    """The gripper's finger as the tool: it collides while the primitive works (context manager)."""

    def __init__(self, drv: Driver) -> None:
        self.drv = drv

    def __enter__(self) -> Finger:
        set_collision(self.drv.m, self.drv.scene.finger_geom, *FINGER_GROUP)
        return self

    def __exit__(self, *exc: object) -> None:
        set_collision(self.drv.m, self.drv.scene.finger_geom, 0, 0)


def _geoms(so: SceneObject) -> tuple[int, ...]:
    return so.particle_geoms if so.body < 0 else so.geoms


def cut(
    drv: Driver, subj: SceneObject, tool: SceneObject | None, aim: SceneObject, *, pieces: bool = True
) -> PrimitiveCheck:
    """Stroke the blade (tool, else the finger) down through ``subj``, aimed at ``aim``. Each stroke
    counts when the blade touches the object and its edge passes within the object's footprint; with
    :data:`CUT_NEED` such strokes the object becomes pieces (when ``pieces``: not for a peel)."""
    missed = _pick_or_fail(drv, tool)
    if missed is not None:
        return missed
    drop, blade_geoms = _blade(drv, tool)
    who = tool.label if tool is not None else "finger"
    hits = 0
    worst = 0.0
    best = [math.inf]

    def watch() -> None:
        m, d = drv.m, drv.d
        for g1 in blade_geoms:
            for g2 in _geoms(subj):
                best[0] = min(best[0], mujoco.mj_geomDistance(m, d, g1, g2, 0.05, None))

    def where() -> tuple[np.ndarray, float]:
        # cut again, or poke a heap of particles (official 0067 onigiri: the finger went down between
        # the four rice particles, at their centroid, and touched none): the one nearest their middle
        if aim.body < 0 and aim.particles:
            xs = drv.d.xpos[list(aim.particles)]
            k = int(np.argmin(np.linalg.norm(xs - xs.mean(axis=0), axis=1)))
            return xs[k].copy(), _piece_top(drv, aim.particle_geoms[k])
        return drv.centre(aim), drv.top_z(aim)

    with Finger(drv) if tool is None else _nothing():
        drv.goto_above(drv.aim(where()[0]))
        for _ in range(CUT_STROKES):
            c0, top = where()  # follow the object if a stroke pushed it
            c = drv.aim(c0)
            drv.move_to((c[0], c[1], top + drop + 0.05))
            best[0] = math.inf
            drv.move_to((c[0], c[1], top + drop - CUT_DEPTH), speed=0.3, monitor=watch)
            edge = _edge(drv, tool)
            # did the blade come down within the object's footprint? Judged at the object's centre
            # height, so that an object resting tilted (on pieces) is judged by where it lies
            edge[2] = drv.centre(subj)[2]
            off = drv.outside_by(subj, edge)
            worst = max(worst, off)
            if best[0] <= CUT_HIT and off <= 0.0:
                hits += 1
        drv.move_to((drv.pos[0], drv.pos[1], TRAVEL_Z))
    if tool is not None:
        drv.put_back(tool)
    if hits >= CUT_NEED and pieces:
        split(drv.scene, subj.label)
    return _cut_verdict(who, subj.label, hits, worst)


def _pick_or_fail(drv: Driver, tool: SceneObject | None) -> PrimitiveCheck | None:
    """Grasp ``tool`` (none: the finger is the tool); the failed check when the grasp missed."""
    if tool is None or drv.pick(tool):
        return None
    drv.move_to((drv.pos[0], drv.pos[1], TRAVEL_Z))
    return fail(
        f"gripper {100 * drv.last_grasp_miss:.1f} cm from the grasp point of {tool.label}: no grasp",
        "grasp",
    )


def _blade(drv: Driver, tool: SceneObject | None) -> tuple[float, tuple[int, ...]]:
    """How far the blade's edge hangs below the grip point, and the blade's geoms."""
    sc = drv.scene
    if tool is None:
        return 0.03, (sc.finger_geom,)  # the finger's half length below the grip point
    low = drv.d.xpos[tool.body][2] - tool.spec.size[2]
    return float(drv.d.site_xpos[sc.gripper_site][2] - low), tool.geoms


def _cut_verdict(who: str, label: str, hits: int, worst: float) -> PrimitiveCheck:
    if hits >= CUT_NEED:
        why = f"{who} passed through {label} in {hits}/{CUT_STROKES} strokes"
    elif worst > 0:
        why = f"{who} passed {100 * worst:.1f} cm beside {label} ({hits}/{CUT_STROKES} strokes cut)"
    else:
        why = f"{who} did not reach {label} ({hits}/{CUT_STROKES} strokes cut)"
    return PrimitiveCheck(hits >= CUT_NEED, why, float(hits), float(CUT_NEED), "strokes through the object")


def _piece_top(drv: Driver, geom: int) -> float:
    """Highest point of a piece (a box) as it lies now: a slab-shaped piece that fell on its side is
    as high as its thickness, not its length."""
    if drv.m.geom_type[geom] == mujoco.mjtGeom.mjGEOM_SPHERE:  # a particle
        return float(drv.d.geom_xpos[geom][2] + drv.m.geom_size[geom][0])
    r = drv.d.geom_xmat[geom].reshape(3, 3)
    return float(drv.d.geom_xpos[geom][2] + np.abs(r[2]) @ drv.m.geom_size[geom])


def _footprint_half(drv: Driver, geoms: tuple[int, ...]) -> np.ndarray:
    """Half extents (world x, y) of the footprint of ``geoms`` now (a tool as it is held)."""
    m, d = drv.m, drv.d
    lo, hi = np.full(2, math.inf), np.full(2, -math.inf)
    for g in geoms:
        h = np.abs(d.geom_xmat[g].reshape(3, 3)[:2]) @ m.geom_size[g]
        lo = np.minimum(lo, d.geom_xpos[g][:2] - h)
        hi = np.maximum(hi, d.geom_xpos[g][:2] + h)
    return (hi - lo) / 2


class _nothing:
    def __enter__(self) -> None:
        return None

    def __exit__(self, *exc: object) -> None:
        return None


def _edge(drv: Driver, tool: SceneObject | None) -> np.ndarray:
    """The blade's cutting point now: the tool's centre at its lowest height (the finger's tip)."""
    d = drv.d
    if tool is None:
        p = d.site_xpos[drv.scene.gripper_site].copy()
        p[2] -= 0.03
        return p
    p = d.xpos[tool.body].copy()
    p[2] -= tool.spec.size[2]
    return p


def mix(drv: Driver, vessel: SceneObject, tool: SceneObject | None, aim: SceneObject) -> PrimitiveCheck:
    """Circle the tool (else the finger) through ``vessel``'s contents, aimed at ``aim``; succeeds when
    the tool touched the contents and they moved (mean displacement ≥ :data:`MIX_MOVE`)."""
    solids = contents(drv, vessel)
    particles = contents_particles(drv, vessel)
    bodies = [so.body for so in solids] + particles
    # how far above the vessel's top each may lie and still be in it: what :func:`contents` and
    # :func:`contents_particles` counted (a solid rests on a board with its whole height above it)
    margins = [2 * so.spec.size[2] + REST_ABOVE for so in solids] + [PARTICLE_IN_SOURCE] * len(particles)
    if not bodies:
        return fail(f"{vessel.label} holds nothing to mix", "mean displacement (m)")
    start_pos = drv.d.xpos[bodies].copy()
    missed = _pick_or_fail(drv, tool)
    if missed is not None:
        return missed
    tool_geoms, offset = _stirring_tip(drv, tool)
    content_geoms = {int(g) for b in bodies for g in np.flatnonzero(drv.m.geom_bodyid == b)}
    touched = [0]
    tool_mask, content_mask = drv.geom_mask(tool_geoms), drv.geom_mask(content_geoms)

    def watch() -> None:
        if drv.touching(tool_mask, content_mask):
            touched[0] += 1

    boxes = _solid_boxes(drv, solids)
    _stir(drv, aim, tool, tool_geoms, offset, watch, boxes)
    moved = float(np.linalg.norm(drv.d.xpos[bodies] - start_pos, axis=1).mean())
    still_in = sum(
        1 for b, up in zip(bodies, margins, strict=True) if drv.inside(vessel, drv.d.xpos[b], above=up)
    ) / len(bodies)
    who = tool.label if tool is not None else "finger"
    return _mix_verdict(who, vessel.label, touched[0], moved, still_in)


def covers(drv: Driver, vessel: SceneObject, tool: SceneObject | None) -> list[SceneObject]:
    """The utensils lying on or in ``vessel`` other than the stirring ``tool``: a lid on its rim, or
    one fallen in onto the food. They stand between the tool and the contents."""
    return [
        so for so in contents(drv, vessel) if so.kind == UTENSIL and (tool is None or so.label != tool.label)
    ]


def _stirring_tip(drv: Driver, tool: SceneObject | None) -> tuple[tuple[int, ...], np.ndarray]:
    """Hold the grasped tool upright; its geoms, and the grip point's offset from its lower tip (the
    finger's tip without a tool)."""
    sc = drv.scene
    if tool is None:
        tip = drv.d.site_xpos[sc.gripper_site].copy()
        tip[2] -= 0.03
        return (sc.finger_geom,), drv.d.site_xpos[sc.gripper_site] - tip
    drv.move_to(drv.pos, quat_about((0, 1, 0), math.pi / 2))
    r = drv.d.xmat[tool.body].reshape(3, 3)
    hx = tool.spec.size[0]
    ends = [np.array([hx, 0, 0]), np.array([-hx, 0, 0])]
    tip_local = min(ends, key=lambda e: float((drv.d.xpos[tool.body] + r @ e)[2]))
    tip = drv.d.xpos[tool.body] + drv.d.xmat[tool.body].reshape(3, 3) @ tip_local
    return tool.geoms, drv.d.site_xpos[sc.gripper_site] - tip


def _stir(
    drv: Driver,
    aim: SceneObject,
    tool: SceneObject | None,
    tool_geoms: tuple[int, ...],
    offset: np.ndarray,
    watch: Callable[[], None],
    boxes: list[tuple[np.ndarray, np.ndarray]],
) -> None:
    """Run the stirring path through ``aim`` with the tip skimming its floor, then put the tool back.
    The tool goes down where no solid of ``boxes`` (footprint centre, half extents) lies: the path
    starts at its first point clear of them and comes round to it at the end."""
    c = drv.aim(drv.site_pos(aim))
    floor = float(drv.d.xpos[aim.body][2] - aim.spec.size[2] + 2 * aim.spec.floor)
    rim = float(drv.d.xpos[aim.body][2] + aim.spec.size[2])
    depth = min(floor + 0.005, rim + MIX_RIM_SLACK - 0.008)  # the tip skims the floor: it pushes the contents
    half = _footprint_half(drv, tool_geoms)
    path = _stir_path(aim.inner, half)
    k = _clear_start(path, c[:2], half, _beside_room(boxes, aim.inner, half))  # where the tip goes down
    path = path[k:] + path[1 : k + 1] if k > 0 else path
    with Finger(drv) if tool is None else _nothing():
        drv.goto_above(c)
        start = np.array([c[0] + path[0][0], c[1] + path[0][1], depth]) + offset
        drv.move_to((start[0], start[1], TRAVEL_Z))
        drv.move_to(start, speed=0.3)
        for dx, dy in path[1:]:
            drv.move_to(np.array([c[0] + dx, c[1] + dy, depth]) + offset, speed=0.35, monitor=watch)
        drv.move_to((drv.pos[0], drv.pos[1], TRAVEL_Z))
    if tool is not None:
        drv.move_to(drv.pos, (1, 0, 0, 0))
        drv.put_back(tool)


def _solid_boxes(drv: Driver, solids: list[SceneObject]) -> list[tuple[np.ndarray, np.ndarray]]:
    """Footprints (centre, half extents) of the solids in the vessel, which a tool must not come down
    on: pressed by the tip, a whole solid is driven into the floor (official 0053 FU 2: the finger
    came down on the ground beef in the middle of the pan and shot it out). Particles roll aside and
    cut pieces are pushed aside: they keep the path as it was (course macaroni and cheese h1, whose
    pots of pieces went on to fail a later grasp when the stir started elsewhere)."""
    return [(drv.d.xpos[so.body][:2].copy(), _footprint_half(drv, so.geoms)) for so in solids]


def _beside_room(
    boxes: list[tuple[np.ndarray, np.ndarray]], inner: tuple[float, float], tool_half: np.ndarray
) -> list[tuple[np.ndarray, np.ndarray]]:
    """The solids that leave the tool room beside them. One that fills the vessel does not (the curry
    paste a mortar was ground to, official EPIC-P04_23 FU 74): the tool would come down wedged between
    it and the wall and lever it out (86% of the contents knocked out), so the path stays as it was."""
    need = 2 * tool_half[:2] + 2 * MIX_WALL_GAP
    return [(bc, bh) for bc, bh in boxes if np.any(np.asarray(bh) + need < np.asarray(inner))]


def _clear_start(
    path: list[tuple[float, float]],
    centre: np.ndarray,
    tool_half: np.ndarray,
    boxes: list[tuple[np.ndarray, np.ndarray]],
) -> int:
    """The first point of ``path`` (offsets from ``centre``) where the tool's footprint, with
    :data:`MIX_WALL_GAP` to spare, overlaps none of ``boxes``; 0 when every point does."""
    for k, (dx, dy) in enumerate(path):
        p = centre + np.array([dx, dy])
        if all(np.any(np.abs(p - bc) > bh + tool_half + MIX_WALL_GAP) for bc, bh in boxes):
            return k
    return 0


def _mix_verdict(who: str, label: str, touched: int, moved: float, still_in: float) -> PrimitiveCheck:
    ok = touched > 0 and moved >= MIX_MOVE and still_in >= MIX_KEPT
    if touched == 0:
        why = f"{who} never touched the contents of {label}"
    elif moved < MIX_MOVE:
        why = f"contents of {label} moved {100 * moved:.1f} cm on average (need {100 * MIX_MOVE:.0f} cm)"
    elif still_in < MIX_KEPT:
        why = f"{1 - still_in:.0%} of the contents were knocked out of {label}"
    else:
        why = f"{who} stirred {label}: contents moved {100 * moved:.1f} cm on average"
    return PrimitiveCheck(ok, why, moved, MIX_MOVE, "mean displacement (m)")


def _stir_path(inner: tuple[float, float], tool_half: np.ndarray) -> list[tuple[float, float]]:
    """The stirring path (x, y offsets from the vessel's centre): a spiral out from the middle whose
    turns lie :func:`stir_pitch` apart, so that the tool passes through every part of the floor and
    pushes what it meets outwards and round, :data:`MIX_TURNS` circles round the outside and the same
    spiral back in, which draws back what the way out pressed against the walls (a star
    of 12 spokes passed beside 12 of 14 particles spread over a bowl: they moved 0.1 cm). The circle
    reaches :data:`MIX_REACH` of the inner half width, but with the tool's own width counted it keeps
    its side :data:`MIX_WALL_GAP` from the walls (a whisk 3 cm across reaching 0.85 of a bowl's inside
    rammed its walls 3 mm deep)."""
    reach = min(
        MIX_REACH * min(inner), min(h - t for h, t in zip(inner, tool_half, strict=True)) - MIX_WALL_GAP
    )
    reach = max(reach, 0.0)
    turns = max(1, math.ceil(reach / stir_pitch(tool_half)))
    out = []
    for k in range(MIX_STEPS * (turns + MIX_TURNS) + 1):
        a = 2 * math.pi * k / MIX_STEPS
        rr = reach * min(1.0, k / (MIX_STEPS * turns))
        out.append((rr * math.cos(a), rr * math.sin(a)))
    return out + out[-2::-1]  # and back in, the way it came


def stir_pitch(tool_half: np.ndarray) -> float:
    """Distance between two turns of the spiral: the band the tool sweeps (its width and a particle's
    diameter on either side, less a quarter for overlap), so that no particle lies between two turns."""
    return float(2 * min(tool_half[:2]) + 1.5 * PARTICLE_RADIUS)


__all__ = ["covers", "cut", "mix", "qmul"]


def matter_point(drv: Driver, matter: SceneObject, vessel: SceneObject | None) -> np.ndarray:
    """Where a tool dipped for ``matter`` goes down: a solid's centre; for particles or pieces, the one
    in ``vessel`` (any, without one) nearest to their middle (four particles scattered over a bowl's
    floor leave their centroid bare: a spoon going down there touches none)."""
    if matter.body >= 0 and not matter.in_pieces:
        return drv.centre(matter)
    xs = drv.d.xpos[list(matter.particles)]
    inside = [p for p in xs if vessel is not None and drv.inside(vessel, p, above=PARTICLE_IN_TARGET)]
    pts = np.array(inside) if inside else xs
    mid = pts.mean(axis=0)
    return pts[int(np.argmin(np.linalg.norm(pts[:, :2] - mid[:2], axis=1)))].copy()


def dip(drv: Driver, tool: SceneObject, matter: SceneObject, source: SceneObject | None) -> PrimitiveCheck:
    """Dip ``tool`` into the vessel holding ``matter`` (a scoop, a loaded brush), or, when no vessel holds
    it, down onto the matter where it lies: succeeds when the tool's tip touched the matter. The matter
    stays where it is; a later transfer takes it from there."""
    from executor.motion.transfer import holder_of

    cut = matter.body < 0 or matter.in_pieces  # particles, or a cut object's pieces (its body is parked)
    bodies = list(matter.particles) if cut else [matter.body]
    vessel = holder_of(drv, bodies, exclude=None) or source
    if vessel is not None and (vessel.body < 0 or not vessel.vessel):
        vessel = None
    if not bodies:
        return fail(f"{matter.label} has no body for the {tool.label} to dip into", "contacts")
    if not drv.pick(tool):
        drv.move_to((drv.pos[0], drv.pos[1], TRAVEL_Z))
        return fail(
            f"gripper {100 * drv.last_grasp_miss:.1f} cm from the grasp point of {tool.label}: no grasp",
            "grasp",
        )
    upright = quat_about((0, 1, 0), math.pi / 2)
    drv.move_to(drv.pos, upright)
    r = drv.d.xmat[tool.body].reshape(3, 3)
    hx = tool.spec.size[0]
    ends = [np.array([hx, 0, 0]), np.array([-hx, 0, 0])]
    tip_local = min(ends, key=lambda e: float((drv.d.xpos[tool.body] + r @ e)[2]))
    tip = drv.d.xpos[tool.body] + r @ tip_local
    offset = drv.d.site_xpos[drv.scene.gripper_site] - tip
    geoms = {int(g) for b in bodies for g in np.flatnonzero(drv.m.geom_bodyid == b)}
    touched = [0]
    tool_mask, matter_mask = drv.geom_mask(tool.geoms), drv.geom_mask(geoms)

    def watch() -> None:
        if drv.touching(tool_mask, matter_mask):
            touched[0] += 1

    c = drv.aim(matter_point(drv, matter, vessel))
    drv.goto_above(c + offset)
    low = _dip_low(drv, matter, vessel, c)
    drv.move_to((c[0] + offset[0], c[1] + offset[1], low + offset[2]), speed=0.2, monitor=watch)
    drv.move_to((drv.pos[0], drv.pos[1], TRAVEL_Z), monitor=watch)
    drv.move_to(drv.pos, (1, 0, 0, 0))
    drv.put_back(tool)
    ok = touched[0] > 0
    where = f" in {vessel.label}" if vessel is not None else ""
    why = f"{tool.label} dipped into {matter.label}" if ok else f"{tool.label} missed {matter.label}{where}"
    return PrimitiveCheck(ok, why, float(touched[0]), 1.0, "contacts")


def _dip_low(drv: Driver, matter: SceneObject, vessel: SceneObject | None, at: np.ndarray) -> float:
    """How low a dipped tool's tip goes: just above ``vessel``'s floor; without a vessel (a stick of
    butter, a garlic clove lying on the table or a board: official 0083 FU 9, 0074 FU 28) into the top
    of the matter by :data:`DIP_INTO`, not down through it onto what it lies on."""
    if vessel is not None:
        return float(drv.d.xpos[vessel.body][2] - vessel.spec.size[2] + 2 * vessel.spec.floor) + 0.006
    if matter.body >= 0 and not matter.in_pieces:
        return drv.top_z(matter) - DIP_INTO
    b = min(matter.particles, key=lambda k: float(np.linalg.norm(drv.d.xpos[k] - at)))
    return float(drv.d.xpos[b][2]) + half_height(drv, b) - DIP_INTO

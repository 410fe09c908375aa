"""Transfers: ``carry`` (pick a body up, put it down in its target) and ``pour`` (tip a source vessel over
its target: particles for liquids and powders, the body itself for a solid; the landed share is
measured, the rest is spilled)."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from executor.motion.checks import (
    PARTICLE_IN_SOURCE,
    PARTICLE_IN_TARGET,
    POUR_ABOVE_SURFACE,
    POUR_ABOVE_VESSEL,
    POUR_SHARE,
    REST_ABOVE,
    SETTLE_SPEED,
    SETTLE_WAIT,
    STAGING_DIST,
    TABLE_ABOVE,
    PrimitiveCheck,
    fail,
)
from executor.motion.driver import SPEED, TRAVEL_Z, Driver, qmul, quat_about
from executor.motion.room import RELEASE_GAP, bottom_z, free_spot, support_z
from executor.scene.bodies import FILM, PARTICLE_GROUP, PARTICLE_RADIUS, PARTICLE_ROLL
from executor.scene.kinds import APPLIANCE, CONTAINER, PARTICLE
from executor.scene.model import SceneObject, set_collision, wake

SQUARE_TOL = 0.003  # m: sides within this of the thinnest are as good to lie on (a cube keeps its face)
SQUARE_MIN_TURN = 0.01  # rad: a held body turned less than this is square already
WEDGED_DEPTH = 0.005  # m: an overlap deeper than the solver's contact give (a few mm)
UNWEDGE_S = 0.2  # s: a body wedged into another is pushed out within 60 steps (measured: carrot salad)
SETTLE_STEP = 0.05  # s: how often a body put down is looked at while it settles
POUR_TILT = 2.2
POUR_LEAD = 0.3  # pivot offset per metre of vessel height (measured: compensates the stream's drift)
#: onto a surface (a piece, a slice, a sheet) the stream stops at its top instead of falling on to a
#: vessel's floor, and drifts less: olive oil from a 14 cm bottle onto a 5.6 cm shrimp on a plate
#: landed 3.2 cm beyond its centre with POUR_LEAD (2/4 on it; course shrimp mango salad FU 83: 1/4),
#: centred with 0.1 (4/4), 1.5 cm short with none (3/4)
POUR_LEAD_SURFACE = 0.1
LIP_FREE = 0.03  # m: inner half width up to which the lead alone aims the stream (measured on bottles)
POUR_ANG_SPEED = 1.0  # rad/s: a slow tilt so the particles flow out instead of being flung
SHAKES = 3  # shakes of the tilted vessel: granular contents that jam in a narrow vessel are shaken loose
SHAKE_TILT = 0.35  # rad: each shake tips the vessel this much further and back
#: a straight lip pours a stream as wide as the contents lie across it: when that is wider than the
#: target's mouth (by more than a particle), the vessel is tipped over a corner, where the two walls
#: gather the stream (water, 128 wide-into-narrow vessel pairs of the kinds table: mean landed share
#: 0.48 -> 0.93, none below 0.5)
CORNER_TILT = 2.6  # rad: steeper, so the particles run down the groove of the corner instead of stalling
CORNER_LEAD = 0.028  # m: a corner's stream lands this far ahead of its lip, whatever the vessel's height
#: a shallow source (a board, plate or tray: walls lower than :data:`SHALLOW` of its inner half width)
#: holds nothing once it is turned level at travel height: celery salt tipped from a cutting board
#: left it 30 cm above the table and landed 15 cm beyond a highball glass (course cocktail FU 7, 0/4).
#: It is tipped where it stands over the target instead, its lower edge just above the rim.
SHALLOW = 0.5
SHALLOW_TILT = 1.2  # rad: the matter slides over the low wall of the lower edge, not flung off it
SHALLOW_CLEAR = 0.015  # m: the lower edge this far above the target's top
SHALLOW_LEAD = 0.01  # m: the edge this far short of the target's middle (the matter leaves it moving on)
#: m/s**2: a particle resting on a carried plate starts to roll at g mu_r / r (rolling friction
#: PARTICLE_ROLL, radius PARTICLE_RADIUS: 1.8 m/s**2); a shallow source is carried at half that
CARRY_ACCEL = 0.5 * 9.81 * PARTICLE_ROLL / PARTICLE_RADIUS
MIN_JERK_PEAK = 10 / math.sqrt(3)  # peak acceleration of a minimum-jerk move of d in T: this * d / T**2
EDGE_STEPS = 5  # segments per radian of a tip about an edge: each chord strays < 0.5 mm from the arc


def carry_one(
    drv: Driver,
    subj: SceneObject,
    target: SceneObject | None,
    aim: SceneObject | None,
    keep: frozenset[str] = frozenset(),
) -> PrimitiveCheck:
    """Carry ``subj`` into ``target`` (aimed at ``aim``, normally the target; None: its table spot).
    Into an appliance with no room left, what an earlier step left on it (not in ``keep``: the unit's
    own objects) is taken off first (:func:`make_room`)."""
    sc = drv.scene
    if not subj.free:
        return fail(f"{subj.label} cannot be picked up", "grasp")
    if target is not None and target.kind == APPLIANCE and target.body >= 0:
        make_room(drv, target, subj, keep)
    if wedged(drv, subj):
        drv.dwell(UNWEDGE_S)  # it is pushed out of what it overlaps first: then the grasp aims at it
    # what already lies in the target: the subject may come to rest on it
    heap = 0.0
    if target is not None and holds(target):
        heap = max(0.0, contents_top(drv, target) - rim_z(drv, target))
    if not drv.pick(subj):
        return fail(
            f"gripper {100 * drv.last_grasp_miss:.1f} cm from the grasp point of {subj.label}: no grasp",
            "grasp",
        )
    hz = subj.spec.size[2]
    held_as = drv.quat
    if aim is not None:
        square_up(drv, subj, aim)
        drop = drop_point(drv, aim, subj)
    else:
        sx, sy = sc.staging[subj.label]
        drop = (sx, sy, 2 * hz + 0.006)
    drop = tuple(drv.aim(drop))
    drv.goto_above(np.array(drop))
    drv.move_to(drop)
    drv.release()
    drv.dwell(0.05)
    drv.move_to((drop[0], drop[1], TRAVEL_Z))
    drv.move_to(drv.pos, held_as)  # turned by square_up: a finger peeling next came down sideways
    drv.dwell(0.25)
    v = settle(drv, subj)
    p = drv.d.xpos[subj.body].copy()
    if target is None:
        sx, sy = sc.staging[subj.label]
        dist = math.hypot(p[0] - sx, p[1] - sy)
        ok = dist <= STAGING_DIST and p[2] <= 2 * hz + TABLE_ABOVE and v < SETTLE_SPEED
        why = f"{subj.label} rests {100 * dist:.1f} cm from its table spot (≤ {100 * STAGING_DIST:.0f} cm)"
        if v >= SETTLE_SPEED:
            why += f", still moving at {v:.2f} m/s"
        return PrimitiveCheck(ok, why, dist, STAGING_DIST, "distance from the spot (m)")
    ins = within(drv, target, p, above=heap + 2 * hz + REST_ABOVE)
    ok = ins and v < SETTLE_SPEED
    if ins:
        on = "on" if target.kind == APPLIANCE or target.spec.flat else "in"
        state = "rests" if ok else "is still moving"
        why = f"{subj.label} {state} {on} {target.label}"
    else:
        miss = drv.outside_by(target, p)
        why = f"{subj.label} landed {100 * miss:.1f} cm outside {target.label}"
    return PrimitiveCheck(ok, why, float(ins), 1.0, "inside the target")


def wedged(drv: Driver, subj: SceneObject) -> bool:
    """``subj`` overlaps another body by more than :data:`WEDGED_DEPTH` (a body a unit made among
    what its vessel holds: the first steps push it out, 2-4 cm away from where a grasp was aimed)."""
    m, d = drv.m, drv.d
    near = [
        int(g)
        for g in range(m.ngeom)
        if m.geom_bodyid[g] not in (subj.body, 0)
        and m.geom_contype[g] | m.geom_conaffinity[g]
        and np.linalg.norm(d.geom_xpos[g] - d.xpos[subj.body]) < 0.3
    ]
    return any(
        mujoco.mj_geomDistance(m, d, g1, g2, 0.01, None) < -WEDGED_DEPTH for g1 in subj.geoms for g2 in near
    )


def make_room(drv: Driver, app: SceneObject, subj: SceneObject, keep: frozenset[str]) -> None:
    """When ``subj`` would find no free spot on ``app`` (a microwave, a grill: a bowl put into a
    microwave that still held the last one stood on it and was not inside), carry what stands
    directly on ``app`` to its table spot, as a cook takes out what is done; ``keep`` and what
    ``subj`` holds stay."""
    _, _, rest = free_spot(drv, app, subj)
    if rest <= support_z(drv, app) + 1e-3:
        return
    sc = drv.scene
    held = {subj.label, *keep, *(so.label for so in contents(drv, subj))}
    top = drv.top_z(app)
    for so in list(sc.objects.values()):
        if so.label in held or so.label not in sc.present or so.body < 0 or not so.free:
            continue
        if so.kind == APPLIANCE or not drv.inside(
            app, drv.d.xpos[so.body], above=2 * so.spec.size[2] + REST_ABOVE
        ):
            continue
        if abs(bottom_z(drv, so) - top) <= TABLE_ABOVE:  # stands on it, not in what stands on it
            carry_one(drv, so, None, None)


def settle(drv: Driver, so: SceneObject) -> float:
    """Let ``so`` come to rest, for at most :data:`SETTLE_WAIT` seconds; its speed (m/s) at the end."""
    waited = 0.0
    v = float(np.linalg.norm(drv.d.cvel[so.body][3:]))
    while v >= SETTLE_SPEED and waited < SETTLE_WAIT - 1e-9:
        drv.dwell(SETTLE_STEP)
        waited += SETTLE_STEP
        v = float(np.linalg.norm(drv.d.cvel[so.body][3:]))
    return v


def carry_pieces(drv: Driver, matter: SceneObject, target: SceneObject, aim: SceneObject) -> PrimitiveCheck:
    """Carry the pieces of a cut object one by one into ``target``; succeeds when most landed.

    A piece has landed when it lies in the target's footprint no higher than resting on what the
    target held before (the criterion :func:`carry_one` applies to each piece): pieces put on a
    board that already carries something rest on it, not on the board."""
    heap = 0.0
    if holds(target):
        heap = max(0.0, contents_top(drv, target) - rim_z(drv, target))
    checks = [carry_one(drv, part, target, aim) for part in matter.piece_parts]
    landed = sum(
        1
        for p in matter.piece_parts
        if drv.inside(target, drv.d.xpos[p.body], above=heap + 2 * p.spec.size[2] + REST_ABOVE)
    )
    share = landed / len(matter.piece_parts)
    why = f"{landed}/{len(matter.piece_parts)} pieces of {matter.label} landed in {target.label}"
    bad = next((c for c in checks if not c.ok), None)
    if bad is not None and share < POUR_SHARE:
        why += f" ({bad.why})"
    return PrimitiveCheck(share >= POUR_SHARE, why, share, POUR_SHARE, "landed share")


def square_up(drv: Driver, subj: SceneObject, holder: SceneObject) -> None:
    """Turn the held ``subj`` (not a vessel: it stays upright) so that it lies on its largest face,
    its sides square to the walls of ``holder``, a walled vessel, as a cook puts a slice into a cup
    (it passes the mouth and lies low, under what comes after). Onto a surface (a board, a food) a
    body keeps its face: garlic slices laid flat on a cut steak found no room side by side, were
    stacked, and the pepper poured after rolled off the stack (official 0046). Set down as it was
    picked up, a slab of watermelon standing on its end stood 8 cm tall in a 10 cm blender cup, a
    second, turned 19 degrees, rested on the rim and fell in on its edge, and what was put in after
    them heaped 7 cm above the rim, where the next pour knocked it off and the lid slid off it
    (official 0021 watermelon-strawberry smoothie FU 38-39). A body of nearly equal sides keeps the
    face it lies on (:data:`SQUARE_TOL`)."""
    if subj.kind in (CONTAINER, APPLIANCE) or not drv.holding or surface(holder) or holder.body < 0:
        return
    r = drv.d.xmat[subj.body].reshape(3, 3)
    size = np.asarray(subj.spec.size)
    up = int(np.argmax(np.abs(r[2])))
    k = up if size[up] <= size.min() + SQUARE_TOL else int(np.argmin(size))
    v = r[:, k] * math.copysign(1.0, float(r[2, k]))
    axis = np.cross(v, (0.0, 0.0, 1.0))
    turn = np.array([1.0, 0.0, 0.0, 0.0])
    if float(np.linalg.norm(axis)) > 1e-9:
        ang = math.atan2(float(np.linalg.norm(axis)), float(v[2]))
        turn = quat_about(tuple(axis / np.linalg.norm(axis)), ang)
    flat = np.zeros(9)
    mujoco.mju_quat2Mat(flat, turn)
    side = flat.reshape(3, 3) @ r[:, (k + 1) % 3]  # a horizontal side of the body once it lies flat
    wall = drv.d.xmat[holder.body].reshape(3, 3)[:, 0]
    yaw = math.atan2(side[1], side[0]) - math.atan2(wall[1], wall[0])
    yaw = (yaw + math.pi / 4) % (math.pi / 2) - math.pi / 4  # the nearest quarter turn
    turn = qmul(quat_about((0, 0, 1), -yaw), turn)
    if 2 * math.acos(min(1.0, abs(float(turn[0])))) > SQUARE_MIN_TURN:
        drv.move_to(drv.pos, qmul(turn, drv.quat))


def drop_point(drv: Driver, vessel: SceneObject, subj: SceneObject) -> tuple[float, float, float]:
    """Where the gripper releases the held ``subj`` over ``vessel``: over a free spot
    (:func:`executor.motion.room.free_spot`), with the body's bottom just above what it will rest on.
    A body lying on its side (its own z axis nearer horizontal than vertical) is held by its grasp
    site on a side face, half its width from its centre: its centre, not the gripper, goes over the
    spot (official 0086 apple turnover FU 27: the filling was set on the dough's edge and fell off,
    "landed 4.5 cm outside dough #4"; EPIC-P04_23 FU 35, the galangal beside the mortar)."""
    x, y, rest = free_spot(drv, vessel, subj)
    lift = float(drv.pos[2]) - bottom_z(drv, subj)  # the gripper above the held body's lowest point
    if abs(float(drv.d.xmat[subj.body][8])) < math.sqrt(0.5):  # on its side
        off = drv.pos[:2] - drv.d.xpos[subj.body][:2]  # the gripper beside the held body's centre
        x, y = x + float(off[0]), y + float(off[1])
    return (x, y, rest + RELEASE_GAP + lift)


def holds(so: SceneObject) -> bool:
    """``so`` has a place where things can lie: a body, or a material's pieces or particles."""
    return so.body >= 0 or bool(so.particles)


def rim_z(drv: Driver, so: SceneObject) -> float:
    """The top of a holder as it stands (a body's top face); of a material, the top of its pieces."""
    if so.body < 0:
        return drv.top_z(so)
    return float(drv.d.xpos[so.body][2] + so.spec.size[2])


def contents_top(drv: Driver, vessel: SceneObject) -> float:
    """Top of whatever lies in ``vessel`` now (its floor when empty; of a material, its pieces' top)."""
    if vessel.body < 0:
        top = drv.top_z(vessel)
    else:
        top = float(drv.d.xpos[vessel.body][2] - vessel.spec.size[2] + 2 * vessel.spec.floor)
    for so in contents(drv, vessel):
        top = max(top, drv.top_z(so))
    for b in contents_particles(drv, vessel):  # a particle's or a piece's top, not its centre
        top = max(top, float(drv.d.xpos[b][2]) + half_height(drv, b))
    return top


def half_height(drv: Driver, body: int) -> float:
    """Half height of a particle (its radius) or of a piece (its box), from the body's geom."""
    m = drv.m
    g = int(m.body_geomadr[body])
    return float(m.geom_size[g][0] if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE else m.geom_size[g][2])


def contents(drv: Driver, vessel: SceneObject) -> list[SceneObject]:
    """The free bodies (present) whose centre lies in ``vessel``, and what is stacked on them: a body
    over its footprint whose bottom rests within :data:`REST_ABOVE` of the top of the contents below
    it (official 0061 club sandwich: the turkey put on the ham on the mayonnaise on the bread was
    above what the bread was taken to hold, "landed 0.0 cm outside bread #5")."""
    sc = drv.scene
    cands = [
        so
        for so in sc.objects.values()
        if so.label != vessel.label and so.body >= 0 and so.free and so.label in sc.present
    ]
    inside = {
        so.label
        for so in cands
        if drv.inside(vessel, drv.d.xpos[so.body], above=2 * so.spec.size[2] + REST_ABOVE)
    }
    if inside:
        top = max(drv.top_z(sc.objects[lab]) for lab in inside)
        over = [
            so
            for so in cands
            if so.label not in inside and drv.inside(vessel, drv.d.xpos[so.body], above=1.0)
        ]
        for so in sorted(over, key=lambda so: float(drv.d.xpos[so.body][2])):
            if bottom_z(drv, so) <= top + REST_ABOVE:
                inside.add(so.label)
                top = max(top, drv.top_z(so))
    return [so for so in cands if so.label in inside]


def contents_particles(drv: Driver, vessel: SceneObject) -> list[int]:
    sc = drv.scene
    out: list[int] = []
    for so in sc.objects.values():
        if so.label in sc.present:
            out.extend(b for b in so.particles if drv.inside(vessel, drv.d.xpos[b], above=PARTICLE_IN_TARGET))
    return out


def holder_of(drv: Driver, bodies: list[int], exclude: str | None) -> SceneObject | None:
    """The free vessel holding most of ``bodies``. On a plate or a sheet (flat) matter lies above its
    top, up to :data:`PARTICLE_IN_TARGET` (cinnamon sprinkled on a plate was held by none, and the add
    after it poured from another plate: official 0011 easy tomato soup)."""
    best, n_best = None, 0
    for so in drv.scene.objects.values():
        if so.kind != CONTAINER or so.label == exclude or not so.free or so.label not in drv.scene.present:
            continue
        above = PARTICLE_IN_TARGET if so.spec.flat else 0.0
        n = sum(1 for b in bodies if drv.inside(so, drv.d.xpos[b], above=above))
        if n > n_best:
            best, n_best = so, n
    return best


def pour(
    drv: Driver, matter: SceneObject, source: SceneObject | None, target: SceneObject, aim: SceneObject
) -> PrimitiveCheck:
    """Pour ``matter`` (a liquid's particles, a solid body, or — when it is the source itself — a
    vessel's contents) from ``source`` into ``target``, aiming at ``aim``."""
    bodies, what, source = _poured(drv, matter, source)
    if matter.body >= 0 and matter.free and matter is not source:
        return carry_one(drv, matter, target, aim)  # a solid: taken out and put in
    if matter.in_pieces:
        return carry_pieces(drv, matter, target, aim)  # pieces are picked out one by one
    source = _pour_source(drv, bodies, source, target)
    if source is not None and matter.in_pieces and source.spec.flat:
        return carry_pieces(drv, matter, target, aim)  # pieces on a board are carried, not poured
    if source is None:
        if _already_in(drv, bodies, target):
            return PrimitiveCheck(
                True, f"{matter.label} already in {target.label}", 1.0, POUR_SHARE, "landed share"
            )
        if matter.in_pieces:
            return carry_pieces(drv, matter, target, aim)
        return fail(f"no vessel holds {matter.label} and it is not in {target.label}", "landed share")
    tracked = [b for b in bodies if _in_source(drv, source, b)]
    if not tracked:
        if _already_in(drv, bodies, target):  # e.g. a retry after a pour that succeeded
            return PrimitiveCheck(
                True, f"{matter.label} already in {target.label}", 1.0, POUR_SHARE, "landed share"
            )
        return fail(f"{source.label} holds none of the {what}", "landed share")
    unwet(drv, tracked)  # a film poured off its surface is particles again
    if surface(target):  # what already lies on it is a film too (oil poured on it while in a bowl)
        wet(drv, contents_particles(drv, target), target)
    deep = food_vessel(drv, target)
    if shallow(source):
        poured = pour_from_shallow(drv, source, aim, tracked)
    else:
        poured = pour_from(drv, source, aim, lead=matter.kind == PARTICLE or matter.body < 0)
    if not poured:
        return fail(
            f"gripper {100 * drv.last_grasp_miss:.1f} cm from the grasp point of {source.label}: no grasp",
            "grasp",
        )
    return _landed(drv, tracked, what, source, target, deep)


def pour_together(
    drv: Driver, matters: list[SceneObject], source: SceneObject, target: SceneObject, aim: SceneObject
) -> list[PrimitiveCheck]:
    """Pour several powders or liquids that lie in one ``source`` into ``target``: one tipping pours
    them all. Each one's landed share is of its particles that were in the source before the first
    pour; one is poured again only when most of those are still in it. (Official 0045 FU 6: the salt
    and black pepper of one bowl sprinkled on a pork chop: the pepper's pour took 3 of the 4 salt
    particles onto the chop; the salt was then judged on the one left, and the second tipping for it
    knocked the chop off its plate: "0/1 of the salt particles landed".)"""
    before = {m.label: [b for b in m.particles if _in_source(drv, source, b)] for m in matters}
    unwet(drv, [b for bs in before.values() for b in bs])
    checks = [pour(drv, matters[0], source, target, aim)]
    for m in matters[1:]:
        tracked = before[m.label]
        left = sum(1 for b in tracked if _in_source(drv, source, b))
        if not tracked or 2 * left > len(tracked):
            checks.append(pour(drv, m, source, target, aim))
            continue
        checks.append(_landed(drv, tracked, f"{m.label} particles", source, target, food_vessel(drv, target)))
    return checks


def _poured(
    drv: Driver, matter: SceneObject, source: SceneObject | None
) -> tuple[list[int], str, SceneObject | None]:
    """The bodies a pour of ``matter`` moves, how they are named, and the source (the matter itself
    when it is a vessel whose contents are poured)."""
    if matter.body < 0 or matter.kind == PARTICLE:
        what = f"pieces of {matter.label}" if matter.in_pieces else f"{matter.label} particles"
        return list(matter.particles), what, source
    if matter is source or (source is None and matter.kind == CONTAINER):
        bodies = contents_particles(drv, matter) + [so.body for so in contents(drv, matter)]
        return bodies, f"contents of {matter.label}", matter
    return [matter.body], matter.label, source


def _pour_source(
    drv: Driver, bodies: list[int], source: SceneObject | None, target: SceneObject
) -> SceneObject | None:
    """The vessel poured from: the unit's source, else (no free vessel, or the matter is not in it)
    the free vessel holding most of the matter, where it is."""
    held = holder_of(drv, bodies, exclude=target.label)
    if source is None or source.kind != CONTAINER or not source.free or source is target:
        return held
    if held is not None and not any(_in_source(drv, source, b) for b in bodies):
        return held  # the matter is not where the unit says: pour it from where it is
    return source


def _already_in(drv: Driver, bodies: list[int], target: SceneObject) -> bool:
    landed = sum(1 for b in bodies if drv.inside(target, drv.d.xpos[b], above=PARTICLE_IN_TARGET))
    return bool(bodies) and landed >= POUR_SHARE * len(bodies)


def _landed(
    drv: Driver,
    tracked: list[int],
    what: str,
    source: SceneObject,
    target: SceneObject,
    deep: SceneObject | None = None,
) -> PrimitiveCheck:
    """The landed share of a pour: of the ``tracked`` bodies (those that were in ``source``), how many
    lie in ``target`` now, and how many were spilled. Onto a food that lay in the vessel ``deep``
    (:func:`food_vessel`), what lies in that vessel, below its rim, is with the food: the olive oil
    poured on the basil mixture in a blender jar rests on the herbs around it (official 0075 FU 32)."""
    # into a vessel: below its rim (+1 cm); onto a piece or a sheet: resting on its top
    above = POUR_ABOVE_VESSEL if target.vessel and not target.spec.flat else POUR_ABOVE_SURFACE
    # what else lies in the target now (what it held, solids that came along with the pour) may heap
    # above its rim: matter resting on that heap has landed as well
    heap = -math.inf  # top of the other contents above the rim
    if holds(target):
        mine = set(tracked)
        rim = rim_z(drv, target)
        tops = [drv.top_z(so) for so in contents(drv, target) if so.body not in mine]
        # a particle's or a piece's top, not its centre (as contents_top): broth poured onto chicken
        # pieces heaped in a pan rested on them and counted as spilled (official 0065, 0/4)
        tops += [
            float(drv.d.xpos[b][2]) + half_height(drv, b)
            for b in contents_particles(drv, target)
            if b not in mine
        ]
        heap = max(tops, default=-math.inf) - rim
    on = [
        b
        for b in tracked
        if within(drv, target, drv.d.xpos[b], above=max(above, heap + half_height(drv, b) + REST_ABOVE))
    ]
    if surface(target):
        wet(drv, on, target)
    if deep is not None:  # not a film: what lies beside the food rests on the vessel's floor
        mine = set(on)
        on += [
            b for b in tracked if b not in mine and drv.inside(deep, drv.d.xpos[b], above=POUR_ABOVE_VESSEL)
        ]
    landed = len(on)
    share = landed / len(tracked)
    spilled = sum(1 for b in tracked if not _in_source(drv, source, b)) - landed
    where = target.label if deep is None else f"{target.label} (in {deep.label})"
    why = f"{landed}/{len(tracked)} of the {what} landed in {where} ({share:.0%}, need {POUR_SHARE:.0%})"
    if spilled > 0:
        why += f"; {spilled / len(tracked):.0%} spilled"
    return PrimitiveCheck(share >= POUR_SHARE, why, share, POUR_SHARE, "landed share")


def within(drv: Driver, target: SceneObject, p: np.ndarray, above: float) -> bool:
    """Does point ``p`` lie in ``target`` (:meth:`Driver.inside`), or, for a target that is now its
    pieces or particles (no body), over their footprint, between their bottom and their top plus
    ``above``? The butter spread on a sliced bread lay on its pieces but was judged against no body
    (official 0016 garlic bread FU 12: "garlic butter landed 0.0 cm outside bread")."""
    if target.body >= 0:
        return drv.inside(target, p, above=above)
    parts = list(target.particles)
    if not parts:
        return False
    zs = [(float(drv.d.xpos[b][2]), half_height(drv, b)) for b in parts]
    low, top = min(z - h for z, h in zs), max(z + h for z, h in zs)
    return drv.outside_by(target, p) == 0.0 and low <= float(p[2]) <= top + above


def surface(target: SceneObject) -> bool:
    """A target that matter lands on rather than in: a piece, a slab, a sheet."""
    return not target.vessel or target.spec.flat


def wet(drv: Driver, bodies: list[int], on: SceneObject) -> None:
    """The particles ``bodies``, landed on the surface ``on``, become a film on it (:data:`FILM`)."""
    m = drv.m
    films = [
        int(g)
        for b in bodies
        for g in np.flatnonzero(m.geom_bodyid == b)
        if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE
    ]
    if not films or not (on.geoms or on.piece_geoms):  # a liquid is no surface; a cut food's pieces are
        return
    for g in (*on.geoms, *on.piece_geoms, m.geom("table_top").id):
        set_collision(m, g, int(m.geom_contype[g]), int(m.geom_conaffinity[g]) | FILM[1])
        wake(m, drv.d, int(m.geom_bodyid[g]))
    for g in films:
        set_collision(m, g, *FILM)
        wake(m, drv.d, int(m.geom_bodyid[g]))


def unwet(drv: Driver, bodies: list[int]) -> None:
    """The film particles among ``bodies``, poured off the surface they had landed on, are particles
    again (:data:`~executor.scene.bodies.PARTICLE_GROUP`): a film touches only its surface and the
    table, so the instant coffee spooned onto a plate and scraped into a bowl fell through the bowl's
    floor onto the table, where the stir's spoon never touched it (official ACT-0010 FU 8), and onion
    powder poured from a plate into a blender jar fell through the jar's walls (official 0011 FU 8)."""
    m = drv.m
    for b in bodies:
        for g in np.flatnonzero(m.geom_bodyid == b):
            if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE and int(m.geom_contype[g]) == FILM[0]:
                set_collision(m, int(g), *PARTICLE_GROUP)
                wake(m, drv.d, b)


def _in_source(drv: Driver, source: SceneObject, body: int) -> bool:
    return drv.inside(source, drv.d.xpos[body], above=PARTICLE_IN_SOURCE)


def shallow(src: SceneObject) -> bool:
    """A board, plate, tray or sheet: its walls are lower than :data:`SHALLOW` of its inner half width."""
    return src.spec.flat or 2 * src.spec.size[2] < SHALLOW * min(src.inner)


def food_vessel(drv: Driver, dest: SceneObject) -> SceneObject | None:
    """The vessel that ``dest``, a food (a body, pieces or particles), lies in, when its walls stand
    higher above its floor than a particle's diameter (a pot, a pan, a jar; not a plate, a board or a
    tray, on which matter beside the food lies beside it): what is poured onto the food and runs off
    it stays in that vessel, with the food. Cream poured on the pasta alfredo in a pan ran off it onto
    the pan's floor (official 0065 FU 274: "0/4 of the cream particles landed in pasta alfredo #5")."""
    if dest.kind == CONTAINER and dest.body >= 0:
        return None
    bodies = [dest.body] if dest.body >= 0 else list(dest.particles)
    holder = holder_of(drv, bodies, exclude=dest.label)
    if holder is None or holder.spec.flat:
        return None
    walls = 2 * (holder.spec.size[2] - holder.spec.floor)
    return holder if walls > 2 * PARTICLE_RADIUS else None


def clear_top(drv: Driver, dest: SceneObject, vessel: SceneObject | None) -> float:
    """The height a vessel poured over ``dest`` must clear: its top, or the top of the ``vessel`` it lies
    in (:func:`food_vessel`) when that is higher. A bottle poured onto the basil mixture in a 20 cm
    blender jar came down to 3 cm over the mixture, through the jar's wall, and pushed the jar 17 cm
    aside (official 0075 pesto linguine FU 32: "0/4 of the olive oil particles landed")."""
    top = drv.top_z(dest)
    return top if vessel is None else max(top, drv.top_z(vessel))


def pour_from_shallow(drv: Driver, src: SceneObject, dest: SceneObject, bodies: list[int]) -> bool:
    """Pick the shallow ``src`` and tip it about +x over ``dest`` (module constants :data:`SHALLOW`…):
    its lower (-y) edge is held :data:`SHALLOW_CLEAR` above ``dest``'s top and :data:`SHALLOW_LEAD`
    short of its middle, with the matter's centroid across the edge over it, while the source turns
    about that edge (:func:`_tip_about_edge`) and is shaken about the grasp; then it is put back."""
    if not drv.pick(src):
        drv.move_to((drv.pos[0], drv.pos[1], TRAVEL_Z))
        return False
    c = drv.aim(drv.site_pos(dest))
    site = drv.site_pos(src)
    off_x = float(drv.d.xpos[bodies][:, 0].mean() - site[0]) if bodies else 0.0
    below = float(site[2] - (drv.d.xpos[src.body][2] - src.spec.size[2]))  # the grasp above the bottom
    top = clear_top(drv, dest, food_vessel(drv, dest))  # over the rim of a vessel the food lies in
    edge = np.array([c[0] - off_x, c[1] + SHALLOW_LEAD, top + SHALLOW_CLEAR])
    phi = SHALLOW_TILT + drv.noise.tilt
    upright = drv.quat
    level = _edge_grip(edge, src.spec.size[1], below, 0.0)
    carry_level(drv, level)
    drv.move_to(level)
    _tip_about_edge(drv, edge, src.spec.size[1], below, upright, 0.0, phi)
    drv.dwell(0.3)
    tipped, at = drv.quat, drv.pos
    steeper = qmul(quat_about((1, 0, 0), SHAKE_TILT), tipped)
    for _ in range(SHAKES):  # sharp jolts about the grasp: what jams against the lower wall comes loose
        drv.move_to(at, steeper, ang_speed=6.0)
        drv.move_to(at, tipped, ang_speed=6.0)
    drv.dwell(0.3)
    _tip_about_edge(drv, edge, src.spec.size[1], below, upright, phi, 0.0)
    drv.move_to((drv.pos[0], drv.pos[1], TRAVEL_Z))
    drv.put_back(src)
    drv.dwell(0.2)
    return True


def carry_level(drv: Driver, p: np.ndarray) -> None:
    """Carry what is held, level, at travel height to over ``p``, accelerating at most
    :data:`CARRY_ACCEL`: a short minimum-jerk move is a violent one (its peak acceleration is
    5.77 d / T**2), and a plate carried 50 cm at travel speed (4.2 m/s**2) left the powder lying on it
    behind, on the table."""
    d = float(np.linalg.norm(np.asarray(p[:2]) - drv.pos[:2]))
    if d <= 0.0:
        return
    t = max(d / SPEED, math.sqrt(MIN_JERK_PEAK * d / CARRY_ACCEL))
    drv.move_to((p[0], p[1], TRAVEL_Z), speed=d / t)


def _edge_grip(edge: np.ndarray, half_y: float, below: float, a: float) -> np.ndarray:
    """Where the gripper holds a shallow source tipped by ``a`` about +x so that the bottom of its
    lower (-y) edge is at ``edge``: the grasp is ``below`` above the bottom, over its centre."""
    return edge - np.array(
        [0.0, -half_y * math.cos(a) + below * math.sin(a), -half_y * math.sin(a) - below * math.cos(a)]
    )


def _tip_about_edge(
    drv: Driver,
    edge: np.ndarray,
    half_y: float,
    below: float,
    upright: np.ndarray,
    a0: float,
    a1: float,
) -> None:
    """Turn the held shallow source from tilt ``a0`` to ``a1`` about its lower edge, which stays at
    ``edge`` (in :data:`EDGE_STEPS` segments per radian). Turned about the grasp, the edge swept from
    the far side of the target to over it, and the matter, which rolls off as soon as the source
    leans, left it while it was still over the far rim: onion powder tipped from a 20 cm plate over a
    blender jar landed 4-6 cm beyond its wall (official 0011 easy tomato soup FU 8: 0/4)."""
    n = max(1, math.ceil(abs(a1 - a0) * EDGE_STEPS))
    for a in np.linspace(a0, a1, n + 1)[1:]:
        q = qmul(quat_about((1, 0, 0), float(a)), upright)
        drv.move_to(_edge_grip(edge, half_y, below, float(a)), q, ang_speed=POUR_ANG_SPEED)


def pour_from(drv: Driver, src: SceneObject, dest: SceneObject, lead: bool) -> bool:
    """Pick ``src``, tilt it over ``dest`` (off by the attempt's aim and tilt errors), put it back.

    The vessel is tipped about +x over its straight lip; when its contents spread across a lip wider
    than ``dest``'s mouth, it is first turned about z so that a corner points to -y and is tipped over
    that corner (:data:`CORNER_TILT`, :data:`CORNER_LEAD`)."""
    if not drv.pick(src):
        drv.move_to((drv.pos[0], drv.pos[1], TRAVEL_Z))
        return False
    c = drv.aim(drv.site_pos(dest))
    vessel = food_vessel(drv, dest)
    top = clear_top(drv, dest, vessel)
    # onto a surface the stream stops at its top; over a vessel's rim above the food it falls into it
    falls = vessel is not None and drv.top_z(vessel) > drv.top_z(dest)
    h = 2 * src.spec.size[2]
    ix, iy = src.inner
    corner = ix - PARTICLE_RADIUS > dest.inner[0]
    tilt = CORNER_TILT if corner else POUR_TILT
    reach = math.hypot(ix, iy) if corner else iy  # from the mouth's centre to where the stream leaves
    lip = max(ix, reach) + 0.03  # the lower lip of the tilted mouth stays clear of the target's rim
    high = top + h + lip
    # tilting about +x points the mouth to -y: the particles leave the mouth moving towards -y, so the
    # pivot is moved towards +y (over a straight lip by a share of the vessel's height)
    y = c[1] + (
        (CORNER_LEAD if corner else (POUR_LEAD_SURFACE if surface(dest) and not falls else POUR_LEAD) * h)
        if lead
        else 0.0
    )
    # a wide vessel's low lip swings out towards +y as it tilts (by |cos tilt| of its reach):
    # beyond a bottle's width, move the pivot back so the lip, where the stream leaves, is over the target
    y -= abs(math.cos(tilt)) * max(0.0, reach - LIP_FREE)
    # over a corner: the vessel is turned about z so that its corner (ix, -iy) points to -y
    turned = qmul(quat_about((0, 0, 1), math.atan2(iy, ix) - math.pi / 2), drv.quat) if corner else None
    drv.goto_above(np.array([c[0], y, high]), turned)
    drv.move_to((c[0], y, high), speed=SPEED)
    level = qmul(quat_about((1, 0, 0), math.pi / 2), drv.quat)
    drv.move_to((c[0], y, high), level, ang_speed=POUR_ANG_SPEED)
    tilted = qmul(quat_about((1, 0, 0), tilt + drv.noise.tilt - math.pi / 2), drv.quat)
    drv.move_to((c[0], y, top + lip), tilted, ang_speed=POUR_ANG_SPEED)
    drv.dwell(0.3)
    steeper = qmul(quat_about((1, 0, 0), SHAKE_TILT), tilted)
    for _ in range(SHAKES):  # what a cook does with a shaker: tip further and back, sharply
        drv.move_to((c[0], y, top + lip), steeper, ang_speed=6.0)
        drv.move_to((c[0], y, top + lip), tilted, ang_speed=6.0)
    drv.dwell(0.3)
    drv.move_to((c[0], y, high), level)
    drv.move_to((c[0], y, high), (1, 0, 0, 0))
    # up to travel height before it is carried back: on the way from ``high`` (as low as 30 cm) the
    # vessel hanging from the gripper swept through a 20 cm blender jar and knocked it over (official
    # ACT-0068 apple cake FU 26; the next step's butter "landed 4.5 cm outside blender jar #2")
    drv.move_to((c[0], y, TRAVEL_Z))
    drv.put_back(src)
    drv.dwell(0.2)
    return True

"""Room in a holder: where a body that is put into (or onto) a vessel, a board or a piece of food is
set down so that it lies on the holder, not on the edge of what already lies there.

The holder's floor (a vessel's), or its top (a board, a sheet, a slice, an appliance), is searched on
a grid of candidate centres, nearest to the middle first; a candidate is free when the footprint of the
body put down, widened by :data:`~executor.motion.checks.ROOM_GAP`, overlaps the footprint of nothing
that lies there now (solid bodies, pieces and particles, each with the extent it has as it lies). With
no free candidate the body goes where what it rests on is lowest. The body is released just above what
is under it (:data:`RELEASE_GAP`), inside the vessel when it fits between the walls, so that it is set
down rather than dropped from the rim onto a heap.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import mujoco
import numpy as np

from executor.motion.checks import ROOM_GAP
from executor.motion.driver import Driver
from executor.scene.kinds import APPLIANCE
from executor.scene.model import SceneObject

GRID = 7  # candidate centres per axis of the free area
RELEASE_GAP = 0.012  # m between the bottom of the released body and what it is set down on
HEIGHT_ABOVE = 0.3  # m above the holder's top where a body still counts as lying on it


@dataclass(frozen=True)
class Footprint:
    """An axis-aligned box in the holder's frame: centre and half widths (x, y), and its top (world z)."""

    x: float
    y: float
    hx: float
    hy: float
    top: float


def _half_extents(drv: Driver, geom: int) -> np.ndarray:
    """Half extents (world x, y, z) of ``geom`` as it lies now."""
    m, d = drv.m, drv.d
    size = m.geom_size[geom]
    if m.geom_type[geom] == mujoco.mjtGeom.mjGEOM_SPHERE:
        return np.full(3, float(size[0]))
    return np.abs(d.geom_xmat[geom].reshape(3, 3)) @ size


def geom_footprint(drv: Driver, holder: SceneObject, geom: int) -> Footprint:
    """The footprint of ``geom`` as it lies now, in ``holder``'s frame (the holder stands upright)."""
    half = _half_extents(drv, geom)
    p = drv.d.geom_xpos[geom]
    lx, ly, _ = drv.local(holder, p)
    return Footprint(float(lx), float(ly), float(half[0]), float(half[1]), float(p[2] + half[2]))


def body_half(drv: Driver, subj: SceneObject) -> np.ndarray:
    """Half extents (world x, y, z) of ``subj`` as it is oriented now."""
    sr = drv.d.xmat[subj.body].reshape(3, 3)
    return np.abs(sr) @ np.asarray(subj.spec.size)


def occupants(drv: Driver, holder: SceneObject, exclude: frozenset[int]) -> list[Footprint]:
    """Footprints of what lies on or in ``holder`` now (bodies in ``exclude`` left out)."""
    sc, m = drv.scene, drv.m
    ix, iy = holder.inner
    out: list[Footprint] = []
    bodies: list[int] = []
    for so in sc.objects.values():
        if so.label not in sc.present or so.label == holder.label:
            continue
        if so.body >= 0 and so.free:
            bodies.append(so.body)
        bodies.extend(so.particles)
    hz = holder.spec.size[2]
    for b in bodies:
        if b in exclude or b == holder.body:
            continue
        lx, ly, lz = drv.local(holder, drv.d.xpos[b])
        if abs(lx) > ix or abs(ly) > iy or not -hz <= lz <= hz + HEIGHT_ABOVE:
            continue
        for g in np.flatnonzero(m.geom_bodyid == b):
            out.append(geom_footprint(drv, holder, int(g)))
    return out


def support_z(drv: Driver, holder: SceneObject) -> float:
    """Height of the surface a body put on ``holder`` rests on when nothing else is there."""
    if holder.body < 0:
        return drv.top_z(holder)
    c = float(drv.d.xpos[holder.body][2])
    hz = holder.spec.size[2]
    if holder.kind == APPLIANCE or not holder.vessel or holder.spec.flat:
        return drv.top_z(holder)
    return c - hz + 2 * holder.spec.floor


def _overlaps(fp: Footprint, x: float, y: float, hx: float, hy: float) -> bool:
    return abs(fp.x - x) < fp.hx + hx + ROOM_GAP and abs(fp.y - y) < fp.hy + hy + ROOM_GAP


def candidates(holder: SceneObject, half: np.ndarray) -> list[tuple[float, float]]:
    """Candidate centres (holder frame) where a body of half widths ``half`` lies within the inside. On a
    food (no walls) a body may overhang the edge by half its half width, its centre well over the top:
    three tomato pieces 1.8 cm thick fit side by side on a 6 cm sandwich only so, with the room's gap
    between them (official 0061 club sandwich FU 87: stacked in its middle, two fell off)."""
    ix, iy = holder.inner
    if not holder.vessel and holder.kind != APPLIANCE:
        half = np.asarray(half) / 2
    sx, sy = max(0.0, ix - half[0]), max(0.0, iy - half[1])
    xs = np.linspace(-sx, sx, GRID) if sx > 0 else np.zeros(1)
    ys = np.linspace(-sy, sy, GRID) if sy > 0 else np.zeros(1)
    pts = [(float(x), float(y)) for x in xs for y in ys]
    return sorted(pts, key=lambda p: (round(p[0] ** 2 + p[1] ** 2, 9), p))


def free_spot(drv: Driver, holder: SceneObject, subj: SceneObject) -> tuple[float, float, float]:
    """Where ``subj`` is set down on ``holder``: the world (x, y) of its centre and the height its
    bottom will rest at."""
    if holder.body < 0:  # onto pieces or particles: on top of them
        return spot_on_matter(drv, holder, subj)
    half = body_half(drv, subj)
    fps = occupants(drv, holder, frozenset((subj.body, *subj.particles)))
    base = support_z(drv, holder)
    best, best_top = (0.0, 0.0), np.inf
    for x, y in candidates(holder, half):
        under = [fp.top for fp in fps if _overlaps(fp, x, y, half[0], half[1])]
        if not under:
            best, best_top = (x, y), base
            break
        if max(under) < best_top - 1e-6:
            best, best_top = (x, y), max(under)
    ix, iy = holder.inner
    rest = max(best_top, base)
    if half[0] > ix or half[1] > iy:  # wider than the inside: it comes to rest on the walls
        rest = max(rest, drv.top_z(holder))
    r = drv.d.xmat[holder.body].reshape(3, 3)
    p = drv.d.xpos[holder.body] + r @ np.array([best[0], best[1], 0.0])
    return (float(p[0]), float(p[1]), rest)


def spot_on_matter(drv: Driver, matter: SceneObject, subj: SceneObject) -> tuple[float, float, float]:
    """Where ``subj`` is set down on a material (a cut object's pieces, particles): on a grid over the
    box round them, nearest to their middle first, a centre over one of its pieces where the body's
    footprint overlaps nothing else lying there; it rests on the highest of the pieces under it. Put
    over their middle, three garlic pieces on three slices of steak stacked there and two tumbled off
    (official 0046 cook beef steak). With no free candidate the body goes where what is under it is
    lowest."""
    own = frozenset(matter.particles)
    mine = [_world_footprint(drv, int(g)) for g in matter.particle_geoms]
    lo, hi = drv.matter_box(matter)
    half = body_half(drv, subj)
    others = [
        fp for fp in _bodies_over(drv, lo, hi, own | {subj.body, *subj.particles}) if fp.top > hi[2] - 1e-3
    ]
    mid = (lo[:2] + hi[:2]) / 2
    sx, sy = (max(0.0, float(v)) for v in (hi[:2] - lo[:2]) / 2 - half[:2])
    pts = [
        (float(mid[0] + x), float(mid[1] + y))
        for x in (np.linspace(-sx, sx, GRID) if sx > 0 else np.zeros(1))
        for y in (np.linspace(-sy, sy, GRID) if sy > 0 else np.zeros(1))
    ]
    pts.sort(key=lambda p: (round((p[0] - mid[0]) ** 2 + (p[1] - mid[1]) ** 2, 9), p))
    best, best_top = (float(mid[0]), float(mid[1])), np.inf
    for x, y in pts:
        if not any(_overlaps(fp, x, y, 0.0, 0.0) for fp in mine):
            continue  # its centre over a gap between the pieces: it tips in
        under = [fp.top for fp in mine if _overlaps(fp, x, y, half[0], half[1])]
        if not any(_overlaps(fp, x, y, half[0], half[1]) for fp in others):
            return (x, y, max(under))
        top = max(under + [fp.top for fp in others if _overlaps(fp, x, y, half[0], half[1])])
        if top < best_top - 1e-6:
            best, best_top = (x, y), top
    return (best[0], best[1], float(best_top if np.isfinite(best_top) else hi[2]))


def _world_footprint(drv: Driver, geom: int) -> Footprint:
    """The footprint of ``geom`` as it lies now, in the world frame."""
    half = _half_extents(drv, geom)
    p = drv.d.geom_xpos[geom]
    return Footprint(float(p[0]), float(p[1]), float(half[0]), float(half[1]), float(p[2] + half[2]))


def _bodies_over(drv: Driver, lo: np.ndarray, hi: np.ndarray, exclude: frozenset[int]) -> list[Footprint]:
    """World footprints of the present bodies and particles whose centre lies over the box ``lo``-``hi``
    and at most :data:`HEIGHT_ABOVE` above it."""
    sc, m = drv.scene, drv.m
    bodies = [
        b
        for so in sc.objects.values()
        if so.label in sc.present
        for b in ((so.body,) if so.body >= 0 and so.free else ()) + so.particles
        if b not in exclude
    ]
    out = []
    for b in bodies:
        p = drv.d.xpos[b]
        if np.all(lo[:2] <= p[:2]) and np.all(p[:2] <= hi[:2]) and lo[2] <= p[2] <= hi[2] + HEIGHT_ABOVE:
            out.extend(_world_footprint(drv, int(g)) for g in np.flatnonzero(m.geom_bodyid == b))
    return out


def bottom_z(drv: Driver, so: SceneObject) -> float:
    """Lowest point of ``so``'s geoms as they lie now."""
    return geoms_bottom(drv, so.geoms)


def geoms_bottom(drv: Driver, geoms: Iterable[int]) -> float:
    """Lowest point of ``geoms`` as they lie now."""
    return min(float(drv.d.geom_xpos[g][2] - _half_extents(drv, g)[2]) for g in geoms)

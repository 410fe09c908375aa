"""Bodies that enter or leave the scene during a run: a made object appears when the unit that makes it
succeeds, a cut object is replaced by its pieces (from then on its label stands for the pieces, which
later units pour, carry one by one, stir or cut again).

A parked body rests on the shelf under the table, asleep, colliding only with the shelf and other parked
bodies. To appear it is moved (``qpos``: which wakes it) to its place, at rest, and gets its collision bits
back; to be parked it goes back to its shelf slot. Both end with ``mj_forward`` so that positions read
before the next step are current. Everything is a pure function of the state: runs stay deterministic.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import mujoco
import numpy as np

from executor.scene import bodies as B
from executor.scene.kinds import APPLIANCE, CONTAINER, FIXTURE, UTENSIL
from executor.scene.model import Scene, SceneObject, park_height, set_collision


def _place(scene: Scene, body: int, pos: Sequence[float], collide: bool) -> None:
    m, d = scene.model, scene.data
    j = int(m.body_jntadr[body])
    if j < 0:
        return  # static
    qa, va = int(m.jnt_qposadr[j]), int(m.jnt_dofadr[j])
    d.qpos[qa : qa + 3] = pos
    d.qpos[qa + 3 : qa + 7] = (1.0, 0.0, 0.0, 0.0)
    d.qvel[va : va + 6] = 0.0
    for g in np.flatnonzero(m.geom_bodyid == body):
        g = int(g)
        if collide:
            bits = scene.collide.get(g)
            if bits is not None:
                set_collision(m, g, *bits)
        elif g in scene.collide:
            set_collision(m, g, *B.PARKED)


def spot_in(scene: Scene, holder: SceneObject | None, size: Sequence[float], label: str) -> np.ndarray:
    """Where a body of half sizes ``size`` is put down (:func:`free_spot_in`), else in ``holder``'s
    middle, on its floor: the pieces there give way to a body made of them (on top of them it rests
    tilted on the heap, and what is put on it slides off)."""
    spot = free_spot_in(scene, holder, size, label)
    if spot is not None:
        return spot
    assert holder is not None
    c = scene.data.xpos[holder.body]
    return np.array([c[0], c[1], _base(holder, c) + size[2] + 0.002])


def _base(holder: SceneObject, c: np.ndarray) -> float:
    """The height things rest on in ``holder`` (centre ``c``): its floor, a sheet's or appliance's top."""
    hs = holder.spec
    return float(c[2] - hs.size[2] + (2 * hs.size[2] if hs.kind == APPLIANCE or hs.flat else 2 * hs.floor))


def free_spot_in(
    scene: Scene,
    holder: SceneObject | None,
    size: Sequence[float],
    label: str,
    without: frozenset[int] = frozenset(),
) -> np.ndarray | None:
    """Where a body of half sizes ``size`` can be put down: on ``holder``'s floor (or top) where its
    footprint overlaps no solid body or piece that lies there (:func:`_boxes`; a grid of spots, nearest
    the middle first), else None; on the table at ``label``'s staging spot when there is no
    holder. A body put into a body it overlaps is pushed out at the first step (a salad made among
    its raisins jumped 2.3 cm sideways, out of the gripper's reach)."""
    d = scene.data
    hx, hy, hz = size
    if holder is None or holder.body < 0:
        x, y = scene.staging.get(label, (0.0, 0.0))
        return np.array([x, y, hz + 0.001])
    c = d.xpos[holder.body]
    base = _base(holder, c)
    ix, iy = holder.inner
    boxes = _boxes(scene, holder, without)
    sx, sy = max(0.0, ix - hx), max(0.0, iy - hy)
    spots = sorted(
        ((float(x), float(y)) for x in np.linspace(-sx, sx, SPOTS) for y in np.linspace(-sy, sy, SPOTS)),
        key=lambda p: (round(p[0] ** 2 + p[1] ** 2, 9), p),
    )
    for x, y in spots:
        if not any(abs(bx - x) < ex + hx and abs(by - y) < ey + hy for bx, by, ex, ey, _ in boxes):
            return np.array([c[0] + x, c[1] + y, base + hz + 0.002])
    return None


SPOTS = 5  # spots per axis of the holder's inside where a made body may appear


def _boxes(
    scene: Scene, holder: SceneObject, without: frozenset[int] = frozenset()
) -> list[tuple[float, float, float, float, float]]:
    """The solid bodies and pieces over ``holder`` now, per geom: centre offset (x, y) from the holder,
    half widths, top. Not the particles of a liquid or powder: they give way to a body made among them
    (a salad set on top of its dressing's particles rested tilted, and what was put on it slid off)."""
    m, d = scene.model, scene.data
    out = []
    for b in _present_bodies(scene):
        if b == holder.body or b in without or not _over(scene, holder, b):
            continue
        for g in np.flatnonzero(m.geom_bodyid == b):
            size = m.geom_size[g]
            if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE:
                half = np.full(3, float(size[0]))
            else:
                half = np.abs(d.geom_xmat[g].reshape(3, 3)) @ size
            p = d.geom_xpos[g] - d.xpos[holder.body]
            out.append(
                (float(p[0]), float(p[1]), float(half[0]), float(half[1]), float(d.geom_xpos[g][2] + half[2]))
            )
    return out


def _present_bodies(scene: Scene) -> list[int]:
    """Free bodies in the scene now (not parked), pieces included, particles not."""
    out = []
    for so in scene.objects.values():
        if so.label not in scene.present:
            continue
        if so.in_pieces:
            out.extend(so.particles)
        elif so.body >= 0 and so.free:
            out.append(so.body)
    return out


def _over(scene: Scene, holder: SceneObject, body: int) -> bool:
    """``body``'s centre lies over ``holder``'s inside, from its floor up to 30 cm above its centre."""
    d = scene.data
    p = d.xpos[body] - d.xpos[holder.body]
    ix, iy = holder.inner
    return abs(p[0]) <= ix and abs(p[1]) <= iy and -holder.spec.size[2] <= p[2] <= 0.3


def appear(scene: Scene, label: str, holder: str | None = None, made_of: Sequence[str] = ()) -> bool:
    """Bring the parked bodies of ``label`` into the scene, in ``holder`` (a label with a body that is
    present) or at its table spot. False when ``label`` has no parked bodies (nothing to do).

    A body that finds no free spot in its holder among the ingredients it is made of (``made_of``: a
    protein shake blended from the strawberry, flaxseed, milk… in a blender cup), and would find one
    without them, takes their place: they leave the scene (:func:`absorb`). Appearing among them, the
    6 cm shake was wedged in the 8.8 cm cup, and lifting it out lifted the cup and all with it
    (official 0043 FU 27). Where it would find none either way (what else lies there fills the
    holder), they stay, as it does."""
    so = scene.obj(label)
    if so is None or not so.made or label in scene.present:
        return False
    h = scene.obj(holder) if holder in scene.present else None
    if so.body >= 0:
        if h is not None and made_of and free_spot_in(scene, h, so.spec.size, label) is None:
            parts = _made_of_in(scene, h, [lab for lab in made_of if lab != label])
            gone = frozenset(b for bodies in parts.values() for b in bodies)
            if free_spot_in(scene, h, so.spec.size, label, gone) is not None:
                absorb(scene, parts)
        _place(scene, so.body, spot_in(scene, h, so.spec.size, label), True)
    else:
        r = B.PARTICLE_RADIUS
        base = spot_in(scene, h, (r, r, r), label)
        for j, b in enumerate(so.particles):
            off = np.array([((j % 3) - 1) * 2.2 * r, ((j // 3) % 2 - 0.5) * 2.2 * r, (j // 6) * 2.2 * r])
            _place(scene, b, base + off, True)
    scene.present.add(label)
    mujoco.mj_forward(scene.model, scene.data)
    return True


def _made_of_in(scene: Scene, holder: SceneObject, labels: Sequence[str]) -> dict[str, list[int]]:
    """The foods and matter of ``labels`` present in ``holder`` (all their bodies over its inside),
    with their bodies."""
    out: dict[str, list[int]] = {}
    for lab in labels:
        o = scene.obj(lab)
        if o is None or lab not in scene.present or o.kind in (APPLIANCE, CONTAINER, FIXTURE, UTENSIL):
            continue
        bodies = list(o.particles) if o.body < 0 or o.in_pieces else ([o.body] if o.free else [])
        if bodies and all(_over(scene, holder, b) for b in bodies):
            out[lab] = bodies
    return out


def absorb(scene: Scene, parts: dict[str, list[int]]) -> None:
    """The labels of ``parts`` (label → its bodies) leave the scene: what a made body is made of is
    it now. Each body goes under the table, out of every collision, and floats there (gravity
    compensated), at rest; the label is no longer present."""
    m, d = scene.model, scene.data
    low = park_height(scene) - ABSORBED_BELOW
    for lab, bodies in parts.items():
        for b in bodies:
            p = d.xpos[b]
            _place(scene, b, (float(p[0]), float(p[1]), low), True)
            for g in np.flatnonzero(m.geom_bodyid == b):
                set_collision(m, int(g), *B.GHOST)
            m.body_gravcomp[b] = 1.0
        scene.present.discard(lab)
    mujoco.mj_forward(m, d)


ABSORBED_BELOW = 0.5  # m below the parking shelf: where a body absorbed into a made one is kept


def split(scene: Scene, label: str) -> bool:
    """Replace ``label``'s body by its pieces, laid where it was, side by side along its x axis; the
    whole body goes to the shelf. False when it has no pieces (or was split already)."""
    so = scene.obj(label)
    if so is None or not so.pieces or so.body < 0 or so.in_pieces:
        return False
    d, m = scene.data, scene.model
    c = d.xpos[so.body].copy()
    r = d.xmat[so.body].reshape(3, 3)
    step = 2 * so.spec.size[0] / len(so.pieces)
    bottom = c[2] - so.spec.size[2]
    for j, b in enumerate(so.pieces):
        g = so.piece_geoms[j]
        phz = float(m.geom_size[g][2])
        off = (j - (len(so.pieces) - 1) / 2) * (step + 0.004)
        p = c + r @ np.array([off, 0.0, 0.0])
        p[2] = bottom + phz + 0.001
        _place(scene, b, p, True)
    park = scene.park.get(so.body)
    if park is not None:
        _place(scene, so.body, park, False)
    # from now on the label is its pieces: a material of several bodies, like a liquid's particles
    scene.objects[label] = dataclasses.replace(
        so,
        body=-1,
        site=-1,
        eq=None,
        geoms=(),
        particles=so.pieces,
        particle_geoms=so.piece_geoms,
        in_pieces=True,
    )
    mujoco.mj_forward(m, d)
    return True
